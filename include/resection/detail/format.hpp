#pragma once
/// \file detail/format.hpp
/// Numbers in the library's messages.

#include <cstdio>
#include <string>

namespace resection::detail {

/// v formatted by printf's `fmt` ("%.6g" by default).
inline std::string format_number(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// "1 iteration", "5 iterations": n and the noun, in the plural unless n is 1.
inline std::string count_of(int n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

}  // namespace resection::detail
