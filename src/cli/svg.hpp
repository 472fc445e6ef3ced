#pragma once
// Small helpers of the SVG writer (plot.hpp): XML escaping, numbers with a decimal point, the
// round length of a scale bar.

#include <cmath>
#include <string>

#include "text.hpp"

namespace resect {

/// Text for XML character data and attribute values.
inline std::string xml_escape(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\'':
        r += "&apos;";
        break;
      default:
        // Control characters are not allowed in XML 1.0 (the reader refuses them anyway).
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t') r += c;
    }
  }
  return r;
}

/// A number for the SVG: always with a decimal point.
inline std::string svg_num(double v) {
  return detail::format_all("%.2f", v);
}

/// 1, 2 or 5 times a power of ten, at most x (x > 0).
inline double nice_below(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  const double m = x / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

}  // namespace resect
