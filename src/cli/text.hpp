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
#include <resection/io/lexer.hpp>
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

/// The fast path of fixed_chars() for a compile-time number of decimals P (0–8): v with P
/// decimals and the decimal separator `point`, written so that its last character is at
/// end[−1] (at most 20 characters); returns its first character, or nullptr when v is not for
/// the fast path. |v|·10^P < 10⁹ is rounded as an integer when its fraction is not within 10⁻⁶
/// of one half: the product's rounding error is below 1.2·10⁻⁷ there, so it rounds as the
/// exact decimal value does.
template <int P>
char* fixed_before(char* end, double v, char point) {
  static_assert(P >= 0 && P <= 8, "the fast path has 0-8 decimals");
  const double a = std::fabs(v) * double(fixed_scale<P>());
  if (!(a < 1e9)) return nullptr;                    // also NaN and ∞
  const auto whole = static_cast<std::uint32_t>(a);  // floor: a ≥ 0
  const double frac = a - double(whole);
  if (!(std::fabs(frac - 0.5) > 1e-6)) return nullptr;
  const std::uint32_t k = whole + (frac > 0.5 ? 1 : 0);  // ≤ 10⁹
  char* p = fixed_digits_before<P>(end, k, point);
  if (std::signbit(v)) *--p = '-';  // to_chars keeps the sign of −0.0001 → "-0.000"
  return p;
}

/// fixed_before<precision>() for a run-time precision in P... (0–8).
template <int... P>
char* fixed_before_dispatch(std::integer_sequence<int, P...>, char* end, double v, int precision,
                            char point) {
  char* p = nullptr;
  (void)((precision == P ? (p = fixed_before<P>(end, v, point), true) : false) || ...);
  return p;
}

/// fixed_before<P>() for a run-time precision; nullptr also for a precision outside 0–8.
inline char* fixed_before(char* end, double v, int precision, char point) {
  if (precision < 0 || precision > 8) return nullptr;
  return fixed_before_dispatch(std::make_integer_sequence<int, 9>(), end, v, precision, point);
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
/// and "%W.Pf" at a fraction of its cost (the tables of 10⁶ points). The lines are built in a
/// buffer of its own and written to the stream in blocks of about 64 KiB (one ostream::write
/// per block, not per line): whatever else is written to that stream while the Row lives must
/// go through it (raw() and end()), and the last block is written by flush() or the destructor.
class Row {
 public:
  explicit Row(std::ostream& os) : os_(os), buf_(kBlock + kSlack) {}
  Row(const Row&) = delete;
  Row& operator=(const Row&) = delete;
  ~Row() { flush(); }

  /// s left-aligned in `width` bytes ("%-Ns"), after `lead` spaces.
  Row& text(const std::string& s, std::size_t width, std::size_t lead = 0) {
    const std::size_t len = lead + std::max(s.size(), width);
    char* const out = room(len);
    std::memset(out, ' ', len);
    std::memcpy(out + lead, s.data(), s.size());
    n_ += len;
    return *this;
  }
  /// v right-aligned in `width` characters with `precision` decimals ("%W.Pf"), after one space.
  Row& num(double v, int width, int precision) {
    Digits d;
    const char* p = detail::fixed_before(d.end(), v, precision, point());
    if (p != nullptr && width <= 40) return field(d, p, width);
    const auto res = fixed_chars(d.buf, d.buf + sizeof d.buf, v, precision);
    if (res.ec != std::errc()) return raw(" " + fmt("%*.*f", width, precision, v));  // > 112
    comma(d.buf, res.ptr);
    const std::size_t len = std::size_t(res.ptr - d.buf);
    const std::size_t n = std::max(len, std::size_t(width)) + 1;
    char* const out = room(n);
    std::memset(out, ' ', n - len);
    std::memcpy(out + n - len, d.buf, len);
    n_ += n;
    return *this;
  }
  /// num(v, W, P) with the width and precision known at compile time: the same characters,
  /// with no dispatch on the precision (the per-point tables).
  template <int W, int P>
  Row& num(double v) {
    static_assert(W >= 1 && W <= 40, "a field of at most 40 characters");
    Digits d;
    const char* p = detail::fixed_before<P>(d.end(), v, point());
    return p != nullptr ? field(d, p, W) : num(v, W, P);
  }
  Row& raw(const std::string& s) { return raw(s.data(), s.size()); }
  Row& raw(const char* s) { return raw(s, std::strlen(s)); }
  Row& raw(const char* s, std::size_t len) {
    std::memcpy(room(len), s, len);
    n_ += len;
    return *this;
  }
  /// Ends the line (a newline) and starts the next one; writes the block when it is full.
  void end() {
    *room(1) = '\n';
    if (++n_ >= kBlock) flush();
  }
  /// Writes the lines not yet written.
  void flush() {
    if (n_ == 0) return;
    os_.write(buf_.data(), std::streamsize(n_));
    n_ = 0;
  }

 private:
  /// A number's digits, written right-aligned at end() (fixed_before()) into spaces.
  struct Digits {
    char buf[112];
    Digits() { std::memset(buf + 16, ' ', sizeof buf - 16); }
    char* end() { return buf + 64; }
  };
  /// The common case of num(): the number (p … d.end() − 1, ≤ 20 characters) right-aligned in
  /// `width` characters after one space — a field of ≤ 41 characters, copied as 48 bytes (a copy
  /// of constant size: a few vector stores, no call); n_ advances by the field only.
  Row& field(Digits& d, const char* p, std::ptrdiff_t width) {
    const std::ptrdiff_t n = std::max<std::ptrdiff_t>(d.end() - p, width) + 1;
    std::memcpy(room(48), d.end() - n, 48);
    n_ += std::size_t(n);
    return *this;
  }
  static char point() { return style().decimal_comma ? ',' : '.'; }
  static constexpr std::size_t kBlock = 65536;  // a block is written once it holds this much
  static constexpr std::size_t kSlack = 4096;   // room for the line that fills it
  /// Where the next `len` bytes go: after the n_ held, or, when they would not fit, at the
  /// start of the buffer once the block is written (grown for a text longer than the buffer).
  char* room(std::size_t len) {
    if (n_ + len > buf_.size()) {
      flush();
      if (len > buf_.size()) buf_.resize(len);
    }
    return buf_.data() + n_;
  }
  std::ostream& os_;
  std::vector<char> buf_;  // the lines of the block, the current one last: buf_[0, n_)
  std::size_t n_ = 0;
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

/// A name the system gave (a file name from the command line) as text every report can hold:
/// each byte that does not belong to a valid UTF-8 sequence, and each byte of a control
/// character (C0: below 0x20 and 0x7F; C1: U+0080–U+009F), written as the four characters \xNN;
/// every other character as it is. JSON, CSV and SVG need valid UTF-8 and XML forbids most control
/// characters; a name that is valid UTF-8 without control characters comes back unchanged.
inline std::string displayable(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  for (std::size_t i = 0; i < name.size();) {
    const auto c = static_cast<unsigned char>(name[i]);
    const std::size_t n = resection::detail::utf8_sequence_length(name, i);
    // C1 controls U+0080–U+009F (UTF-8 C2 80 … C2 9F; U+009B is a terminal's CSI): bytes too
    const bool c1 = n == 2 && c == 0xC2 && static_cast<unsigned char>(name[i + 1]) <= 0x9F;
    if (n == 0 || c < 0x20 || c == 0x7F || c1) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
      ++i;
    } else {
      out.append(name.substr(i, n));
      i += n;
    }
  }
  return out;
}

/// The number of characters of s (UTF-8 code points, not bytes).
inline std::size_t code_points(const std::string& s) {
  std::size_t chars = 0;
  for (const char c : s) chars += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return chars;
}

/// s right-aligned in `width` characters (UTF-8 code points, not bytes).
inline std::string pad_left(const std::string& s, std::size_t width) {
  const std::size_t chars = code_points(s);
  return chars >= width ? s : std::string(width - chars, ' ') + s;
}

/// s left-aligned in `width` characters ("%-*s" in code points, not bytes).
inline std::string pad_right(const std::string& s, std::size_t width) {
  const std::size_t chars = code_points(s);
  return chars >= width ? s : s + std::string(width - chars, ' ');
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
