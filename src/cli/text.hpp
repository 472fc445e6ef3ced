#pragma once
// How resect's text report writes: the language (--lang), the decimal separator
// (--decimal-comma) and the unit of angles (--angles). The JSON and CSV outputs do not use it:
// they stay language-neutral, with decimal points and angles in degrees.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <resection/resection.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <variant>
#include <vector>

namespace resect {

/// The text report's style; set once by main() before anything is written.
struct Style {
  enum class Angles { deg, gon, rad, dms };
  Angles angles = Angles::deg;  ///< --angles: degrees (with ° ′ ″ beside the EOP), gon, rad, DMS
  bool decimal_comma = false;  ///< --decimal-comma: 153,010 instead of 153.010
  bool portuguese = false;     ///< --lang pt
};

inline Style& style() {
  static Style s;
  return s;
}

namespace detail {

/// The decimal digits of k, at least min_digits of them (leading zeros), written so that the
/// last one is at end[−1]; returns the first. Two digits per division.
/// "00" "01" … "99".
inline constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

inline char* digits_before(char* end, std::uint32_t k, int min_digits) {
  const char* kPairs = kDigitPairs;
  char* p = end;
  while (k >= 100) {
    const std::uint32_t r = k % 100;
    k /= 100;
    p -= 2;
    p[0] = kPairs[2 * r];
    p[1] = kPairs[2 * r + 1];
  }
  if (k >= 10) {
    p -= 2;
    p[0] = kPairs[2 * k];
    p[1] = kPairs[2 * k + 1];
  } else {
    *--p = char('0' + k);
  }
  while (end - p < min_digits) *--p = '0';
  return p;
}

/// 10^P.
template <int P>
constexpr std::uint32_t fixed_scale() {
  if constexpr (P == 0)
    return 1;
  else
    return 10 * fixed_scale<P - 1>();
}

/// fixed_before() for a compile-time number of decimals P: k = round(|v|·10^P) < 10⁹ split
/// into its integer part and P decimals (divisions by constants).
template <int P>
char* fixed_digits_before(char* end, std::uint32_t k, char point) {
  constexpr std::uint32_t kScale = fixed_scale<P>();
  char* p = end;
  if constexpr (P > 0) {  // exactly P decimals, two at a time: no data-dependent branch
    std::uint32_t f = k % kScale;
    for (int i = 0; i < P / 2; ++i) {
      const std::uint32_t r = f % 100;
      f /= 100;
      p -= 2;
      p[0] = kDigitPairs[2 * r];
      p[1] = kDigitPairs[2 * r + 1];
    }
    if constexpr (P % 2 == 1) *--p = char('0' + f);
    *--p = point;
  }
  return digits_before(p, k / kScale, 1);
}

/// fixed_digits_before<precision>() for a run-time precision in P... (0–8).
template <int... P>
char* fixed_digits_dispatch(std::integer_sequence<int, P...>, int precision, char* end,
                            std::uint32_t k, char point) {
  char* p = nullptr;
  (void)((precision == P ? (p = fixed_digits_before<P>(end, k, point), true) : false) || ...);
  return p;
}

/// The fast path of fixed_chars(): v with `precision` decimals and the decimal separator `point`,
/// written so that its last character is at end[−1] (at most 20 characters); returns its first
/// character, or nullptr when v is not for the fast path. |v|·10^p < 10⁹ with p ≤ 8 is rounded
/// as an integer when its fraction is not within 10⁻⁶ of one half: the product's rounding error
/// is below 1.2·10⁻⁷ there, so it rounds as the exact decimal value does.
inline char* fixed_before(char* end, double v, int precision, char point) {
  static constexpr double kPow10[] = {1, 10, 100, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8};
  if (precision < 0 || precision > 8) return nullptr;
  const double a = std::fabs(v) * kPow10[precision];
  if (!(a < 1e9)) return nullptr;                    // also NaN and ∞
  const auto whole = static_cast<std::uint32_t>(a);  // floor: a ≥ 0
  const double frac = a - double(whole);
  if (!(std::fabs(frac - 0.5) > 1e-6)) return nullptr;
  const std::uint32_t k = whole + (frac > 0.5 ? 1 : 0);  // ≤ 10⁹
  char* p = fixed_digits_dispatch(std::make_integer_sequence<int, 9>(), precision, end, k, point);
  if (std::signbit(v)) *--p = '-';  // to_chars keeps the sign of −0.0001 → "-0.000"
  return p;
}

}  // namespace detail

/// std::to_chars(first, last, v, std::chars_format::fixed, precision), the same characters,
/// faster for the tables' numbers (detail::fixed_before()); everything else goes to to_chars.
inline std::to_chars_result fixed_chars(char* first, char* last, double v, int precision) {
  char buf[24];
  const char* p = detail::fixed_before(buf + sizeof buf, v, precision, '.');
  if (p == nullptr) return std::to_chars(first, last, v, std::chars_format::fixed, precision);
  const std::ptrdiff_t len = buf + sizeof buf - p;
  if (last - first < len) return {last, std::errc::value_too_large};
  std::memcpy(first, p, std::size_t(len));
  return {first + len, std::errc()};
}

/// The decimal point of a formatted number turned into a comma (when --decimal-comma).
inline void comma(char* first, char* last) {
  if (style().decimal_comma)
    for (char* c = first; c != last; ++c)
      if (*c == '.') *c = ',';
}

/// In a text not formatted here (the library's messages): every '.' between two digits.
inline std::string comma_text(std::string s) {
  if (!style().decimal_comma) return s;
  for (std::size_t i = 1; i + 1 < s.size(); ++i)
    if (s[i] == '.' && std::isdigit(static_cast<unsigned char>(s[i - 1])) != 0 &&
        std::isdigit(static_cast<unsigned char>(s[i + 1])) != 0)
      s[i] = ',';
  return s;
}

namespace detail {

using FmtArg = std::variant<int, long, long long, unsigned, unsigned long, unsigned long long,
                            double, const char*>;

template <typename T>
FmtArg fmt_arg(T v) {
  if constexpr (std::is_floating_point_v<T>)
    return double(v);
  else if constexpr (std::is_pointer_v<T>)
    return static_cast<const char*>(v);
  else if constexpr (sizeof(T) < sizeof(int))
    return int(v);  // what the default argument promotions make of char, short, bool
  else
    return v;
}

/// snprintf into a std::string, of any length.
template <typename... Args>
std::string format_all(const char* format, Args... args) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, format, args...);
  if (n < 0) return std::string();
  if (std::size_t(n) < sizeof buf) return std::string(buf, std::size_t(n));
  std::string s(std::size_t(n) + 1, '\0');
  std::snprintf(s.data(), s.size(), format, args...);
  s.resize(std::size_t(n));
  return s;
}

/// printf one conversion at a time, so that only the numbers' decimal points become commas
/// (not those of the literal text, file names or point ids).
inline std::string format_pieces(const char* format, const std::vector<FmtArg>& args) {
  std::string out;
  std::size_t a = 0;
  auto next_int = [&]() {
    return a < args.size() ? std::visit(
                                 [](auto v) {
                                   if constexpr (std::is_pointer_v<decltype(v)>)
                                     return 0;
                                   else
                                     return int(v);
                                 },
                                 args[a++])
                           : 0;
  };
  const char* p = format;
  while (*p != '\0') {
    if (*p != '%') {
      out += *p++;
      continue;
    }
    if (p[1] == '%') {
      out += '%';
      p += 2;
      continue;
    }
    const char* q = p + 1;
    int stars[2] = {0, 0};
    int num_stars = 0;
    while (*q != '\0' && std::strchr("-+ #0", *q) != nullptr) ++q;
    if (*q == '*') {
      stars[num_stars++] = next_int();
      ++q;
    }
    while (std::isdigit(static_cast<unsigned char>(*q)) != 0) ++q;
    if (*q == '.') {
      ++q;
      if (*q == '*') {
        stars[num_stars++] = next_int();
        ++q;
      }
      while (std::isdigit(static_cast<unsigned char>(*q)) != 0) ++q;
    }
    while (*q != '\0' && std::strchr("hljztL", *q) != nullptr) ++q;
    if (*q == '\0' || a >= args.size()) break;  // a malformed format: stop there
    const char conversion = *q++;
    const std::string spec(p, q);
    std::string piece = std::visit(
        [&](auto v) {
          return num_stars == 0   ? format_all(spec.c_str(), v)
                 : num_stars == 1 ? format_all(spec.c_str(), stars[0], v)
                                  : format_all(spec.c_str(), stars[0], stars[1], v);
        },
        args[a++]);
    if (std::strchr("fFeEgGaA", conversion) != nullptr)
      comma(piece.data(), piece.data() + piece.size());
    out += piece;
    p = q;
  }
  return out;
}

}  // namespace detail

/// printf into a std::string; the numbers with the report's decimal separator.
template <typename... Args>
std::string fmt(const char* format, Args... args) {
  if (!style().decimal_comma) return detail::format_all(format, args...);
  return detail::format_pieces(format, {detail::fmt_arg(args)...});
}

/// The lines of a per-point table, built with std::to_chars: the same text as printf's "%-Ns"
/// and "%W.Pf" at a fraction of its cost (the tables of 10⁶ points). The lines are written to
/// the stream in blocks of about 64 KiB (one ostream::write per block, not per line): whatever
/// else is written to that stream while the Row lives must go through it (raw() and end()), and
/// the last block is written by flush() or the destructor.
class Row {
 public:
  explicit Row(std::ostream& os) : os_(os) { line_.reserve(kBlock + 256); }
  Row(const Row&) = delete;
  Row& operator=(const Row&) = delete;
  ~Row() { flush(); }

  /// s left-aligned in `width` bytes ("%-Ns"), after `lead` spaces.
  Row& text(const std::string& s, std::size_t width, std::size_t lead = 0) {
    line_.append(lead, ' ');
    line_ += s;
    if (s.size() < width) line_.append(width - s.size(), ' ');
    return *this;
  }
  /// v right-aligned in `width` characters with `precision` decimals ("%W.Pf"), after one space.
  Row& num(double v, int width, int precision) {
    char buf[64];
    char* const end = buf + sizeof buf;
    std::memset(end - 40, ' ', 40);
    char* p = detail::fixed_before(end, v, precision, style().decimal_comma ? ',' : '.');
    if (p != nullptr &&
        width <= 40) {  // the common case: the space, the padding and the number in one append
      // (the padding written before the number: spaces under its ≤ 20 characters)
      const std::ptrdiff_t field = std::max<std::ptrdiff_t>(end - p, width);
      p = end - field;
      *--p = ' ';
      line_.append(p, std::size_t(end - p));
      return *this;
    }
    const auto res = fixed_chars(buf, buf + sizeof buf, v, precision);
    line_ += ' ';
    if (res.ec != std::errc()) {  // beyond 64 characters: printf's own way
      line_ += fmt("%*.*f", width, precision, v);
      return *this;
    }
    comma(buf, res.ptr);
    const std::size_t len = std::size_t(res.ptr - buf);
    if (len < std::size_t(width)) line_.append(std::size_t(width) - len, ' ');
    line_.append(buf, len);
    return *this;
  }
  Row& raw(const std::string& s) {
    line_ += s;
    return *this;
  }
  Row& raw(const char* s) {
    line_ += s;
    return *this;
  }
  /// Ends the line (a newline) and starts the next one; writes the block when it is full.
  void end() {
    line_ += '\n';
    if (line_.size() >= kBlock) flush();
  }
  /// Writes the lines not yet written.
  void flush() {
    if (line_.empty()) return;
    os_.write(line_.data(), std::streamsize(line_.size()));
    line_.clear();
  }

 private:
  static constexpr std::size_t kBlock = 65536;
  std::ostream& os_;
  std::string line_;  // the lines of the block, the current one last
};

// ---- Angles: radians inside, the --angles unit in the text report.

/// An angle [rad] as a number of the report's unit (DMS: degrees).
inline double angle_number(double rad) {
  switch (style().angles) {
    case Style::Angles::gon:
      return rad * 200.0 / resection::pi<double>();
    case Style::Angles::rad:
      return rad;
    default:
      return resection::rad_to_deg(rad);
  }
}

/// The names of the --angles units, in the order of Style::Angles.
struct AngleUnitNames {
  const char* suffix;  ///< after a number: "°", " gon", " rad" (DMS: the string has its own)
  const char* header;  ///< in a table header: "°", "gon", "rad", "° ′ ″"
};

inline const AngleUnitNames& angle_unit_names() {
  static const AngleUnitNames names[4] = {
      {"°", "°"}, {" gon", "gon"}, {" rad", "rad"}, {"", "° ′ ″"}};
  return names[static_cast<int>(style().angles)];
}

/// The unit's symbol after a number: "°", " gon", " rad" (DMS: the string carries its own).
inline const char* angle_suffix() {
  return angle_unit_names().suffix;
}

/// The unit as a table header says it: "°", "gon", "rad", "° ′ ″".
inline const char* angle_unit() {
  return angle_unit_names().header;
}

/// Degrees as ±D° MM′ SS.ss″ (decimals: digits of the seconds).
inline std::string dms(double deg, int decimals = 2) {
  if (!std::isfinite(deg)) return "nan";
  const bool negative = deg < 0;
  const double scale = std::pow(10.0, decimals);
  // Round once, in units of the last printed digit of the seconds, so 59.999″ carries over.
  const double total = std::round(std::fabs(deg) * 3600.0 * scale);
  const double per_degree = 3600.0 * scale, per_minute = 60.0 * scale;
  const long long d = static_cast<long long>(total / per_degree);
  const double rest = total - static_cast<double>(d) * per_degree;
  const long long m = static_cast<long long>(rest / per_minute);
  const double s = (rest - static_cast<double>(m) * per_minute) / scale;
  return fmt("%s%lld° %02lld′ %0*.*f″", negative && total > 0 ? "-" : "", d, m, decimals + 3,
             decimals, s);
}

/// s right-aligned in `width` characters (UTF-8 code points, not bytes).
inline std::string pad_left(const std::string& s, std::size_t width) {
  std::size_t chars = 0;
  for (const char c : s) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return chars >= width ? s : std::string(width - chars, ' ') + s;
}

/// An angle [rad] in the report's unit, right-aligned in `width` characters, without the unit:
/// `decimals` decimals in degrees and gon, two more in radians, DMS with the seconds to
/// decimals − 4 digits (1″ ≈ 3·10⁻⁴°).
inline std::string angle_field(double rad, int width, int decimals) {
  switch (style().angles) {
    case Style::Angles::rad:
      return fmt("%*.*f", width, decimals + 2, rad);
    case Style::Angles::dms:
      return pad_left(dms(resection::rad_to_deg(rad), std::max(0, decimals - 4)),
                      std::size_t(width));
    default:
      return fmt("%*.*f", width, decimals, angle_number(rad));
  }
}

/// An angle [rad] in `digits` significant digits ("%.*g") of the report's unit, without the
/// unit (DMS: the seconds to two decimals).
inline std::string angle_short(double rad, int digits) {
  return style().angles == Style::Angles::dms ? dms(resection::rad_to_deg(rad), 2)
                                              : fmt("%.*g", digits, angle_number(rad));
}

/// An angle [rad] with its unit, for running text ("30.0000000°", "33.3333333 gon", ...).
inline std::string angle_text(double rad, int decimals) {
  return angle_field(rad, 0, decimals) + angle_suffix();
}

}  // namespace resect
