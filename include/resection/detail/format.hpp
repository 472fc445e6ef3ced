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

}  // namespace resection::detail
