// The CLI's text layer (src/cli/text.hpp, lang_pt.hpp, svg.hpp): the Portuguese catalogue,
// the decimal comma, the angle units, XML escaping.

#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lang_pt.hpp"
#include "lang_pt_messages.hpp"
#include "svg.hpp"

namespace {

/// The random values each formatting test compares with its reference: fewer in the sanitizer
/// build (Debug, no NDEBUG), where they add no check that the Release run has not made.
#ifdef NDEBUG
constexpr int kRandomValues = 20000;
#else
constexpr int kRandomValues = 2000;
#endif

/// The printf conversions of a format, in order ("%-12s", "%.4f", ...).
std::vector<std::string> conversions(const std::string& format) {
  static const std::regex spec(
      R"(%[-+ #0]*(\*|[0-9]+)?(\.(\*|[0-9]+))?(hh|h|ll|l|j|z|t|L)?[diouxXeEfFgGaAcspn%])");
  std::vector<std::string> out;
  for (std::sregex_iterator it(format.begin(), format.end(), spec), end; it != end; ++it)
    out.push_back(it->str());
  return out;
}

/// Sets the style for one test and restores the default after it.
struct StyleScope {
  explicit StyleScope(resect::Style s) { resect::style() = s; }
  ~StyleScope() { resect::style() = resect::Style{}; }
  StyleScope(const StyleScope&) = delete;
  StyleScope& operator=(const StyleScope&) = delete;
};

}  // namespace

TEST_CASE("the Portuguese catalogue keeps every printf conversion, in order", "[cli]") {
  std::set<std::string> english;
  for (const auto& entry : resect::kPortuguese) {
    INFO(entry[0]);
    CHECK(english.insert(entry[0]).second);  // no English text twice
    CHECK(conversions(entry[0]) == conversions(entry[1]));
    CHECK(std::string(entry[1]).size() > 0);
  }
  CHECK(english.size() > 100);
  // Every status the library can report has its Portuguese name (the summary table uses it).
  for (int k = 0; k < int(resection::kNumStatus); ++k)
    CHECK(english.count(resection::to_string(resection::Status(k))) == 1);
}

TEST_CASE("tr: English by default, Portuguese with --lang pt", "[cli]") {
  CHECK(std::string(resect::tr("\nQuality control\n")) == "\nQuality control\n");
  resect::Style pt;
  pt.portuguese = true;
  StyleScope scope(pt);
  CHECK(std::string(resect::tr("\nQuality control\n")) == "\nControle de qualidade\n");
  CHECK(std::string(resect::tr("converged")) == "convergiu");
  CHECK(std::string(resect::tr("not in the catalogue")) == "not in the catalogue");
}

namespace {

/// The number of "{}" in a pattern of the message catalogue.
int holes(const std::string& s) {
  int k = 0;
  for (std::size_t at = s.find("{}"); at != std::string::npos; at = s.find("{}", at + 2)) ++k;
  return k;
}

/// A pattern with every "{}" replaced by `part`.
std::string filled(std::string s, const std::string& part) {
  for (std::size_t at = s.find("{}"); at != std::string::npos; at = s.find("{}", at + part.size()))
    s.replace(at, 2, part);
  return s;
}

}  // namespace

TEST_CASE("the catalogue of library messages: same parts, each pattern reachable", "[cli]") {
  resect::Style pt;
  pt.portuguese = true;
  StyleScope scope(pt);
  std::set<std::string> english;
  for (const auto& entry : resect::kPortugueseMessages) {
    INFO(entry[0]);
    CHECK(english.insert(entry[0]).second);
    CHECK(holes(entry[0]) == holes(entry[1]));
    // Filled with a number, the pattern is translated by itself, not by an earlier one.
    std::string out;
    CHECK(resect::detail::translate(filled(entry[0], "17"), &out));
    CHECK(out == filled(entry[1], "17"));
  }
}

TEST_CASE("tr_message: nested messages, clauses, and what has no translation", "[cli]") {
  const std::string message =
      "did not converge in 50 iterations; the last correction was 0.12 m and 0.0003 rad; the "
      "geometry is weak: the rays to the control points lie within 2.5° of their mean direction "
      "(a narrow bundle), where a shift of the camera and a rotation of the image move the photo "
      "points alike: add priors of the position or the attitude, or control points at other "
      "depths; too few points for the self-calibration: 6 points leave a redundancy of 3 for 3 "
      "interior parameters (fewer than twice as many): add control points over the whole image, "
      "or estimate fewer parameters";
  CHECK(resect::tr_message(message) == message);  // English: as it is
  resect::Style pt;
  pt.portuguese = true;
  StyleScope scope(pt);
  CHECK(resect::tr_message(message) ==
        "não convergiu em 50 iterações; a última correção foi de 0.12 m e 0.0003 rad; a "
        "geometria é fraca: os raios até os pontos de apoio estão a menos de 2.5° da sua direção "
        "média (um feixe estreito), onde um deslocamento da câmara e uma rotação da imagem movem "
        "os pontos da foto do mesmo modo: acrescente injunções a priori da posição ou da "
        "atitude, ou pontos de apoio em outras profundidades; pontos de menos para a "
        "autocalibração: 6 pontos deixam uma redundância de 3 para 3 parâmetros de orientação "
        "interior (menos que o dobro): acrescente pontos de apoio sobre toda a imagem, ou estime "
        "menos parâmetros");
  // A message inside a message, and a point named by id and line.
  CHECK(resect::tr_message(
            "the adjustment from the given approximation failed (point A7 (line 12) is behind "
            "the camera at the solution (Qz ≥ 0): check the approximation, the sign of f and the "
            "point's identification); the closed-form start was used instead") ==
        "o ajustamento a partir da aproximação dada falhou (ponto A7 (linha 12) está atrás da "
        "câmara na solução (Qz ≥ 0): verifique a aproximação, o sinal de f e a identificação do "
        "ponto); usou-se a solução direta em seu lugar");
  // A tail after the first part: the shortest part that lets the rest match.
  CHECK(resect::tr_message("converged, but dragged away: the best pose from three points agrees "
                           "with 4 of 12 points (outside it: 1, 2, 3, … (8 in all)), and those "
                           "fit their own adjustment more than 3 times better (RMS) than this "
                           "one: gross blunders — check those points, or remove them with "
                           "--snooping or --robust (library: data_snooping(), "
                           "robust_adjustment())") ==
        "convergiu, mas foi arrastado para longe: a melhor orientação a partir de três pontos "
        "concorda com 4 de 12 pontos (fora dele: 1, 2, 3, … (8 ao todo)), e esses se ajustam no "
        "seu próprio ajustamento mais de 3 vezes melhor (RMS) que neste: erros grosseiros — "
        "verifique esses pontos, ou remova-os com --snooping ou --robust (biblioteca: "
        "data_snooping(), robust_adjustment())");
  // Two causes that begin alike: the first cause's pattern fits the pair whole (its first part
  // reaching into the second cause), so the pair is translated clause by clause.
  std::string out;
  const std::string flat_f =
      "the control points are flat (relief 0 % of their extent) and one image of a plane "
      "determines eight parameters (a homography), not the six of the pose and f, x0, y0: fix f "
      "or the principal point, or add control points at other heights";
  const std::string flat_square =
      "the control points are flat (relief 0 % of their extent) and seen square-on (the optical "
      "axis 0.5° from their normal), where f and the distance to them scale the image alike, and "
      "a shift of the principal point moves it as a shift of the camera does: fix f, x0 and y0, or "
      "add control points at other heights or an oblique view";
  std::string first, second, pair;
  REQUIRE(resect::detail::translate(flat_f, &first));
  REQUIRE(resect::detail::translate(flat_square, &second));
  CHECK(resect::detail::translate(flat_f + "; " + flat_square, &pair));
  CHECK(pair == first + "; " + second);
  // An id of three words joined by hyphens is not a sentence left in English.
  CHECK(resect::detail::translate("point abc-def-ghi", &out));
  // A sentence the catalogue does not have: left in English, and said so.
  CHECK_FALSE(resect::detail::translate("the geometry is weak: a cause nobody wrote down", &out));
  CHECK(out == "a geometria é fraca: a cause nobody wrote down");
  CHECK_FALSE(resect::detail::translate("something else entirely", &out));
  CHECK(out == "something else entirely");
  // A part that is a number or an id needs no translation.
  CHECK(resect::detail::translate("point P-12", &out));
  CHECK(out == "ponto P-12");
}

TEST_CASE("decimal comma: only the numbers of the conversions", "[cli]") {
  using resect::fmt;
  CHECK(fmt("point P1.5 at %.3f mm, %d iterations, %s", 153.01, 5, "data/x.txt") ==
        "point P1.5 at 153.010 mm, 5 iterations, data/x.txt");
  resect::Style comma;
  comma.decimal_comma = true;
  StyleScope scope(comma);
  CHECK(fmt("point P1.5 at %.3f mm, %d iterations, %s", 153.01, 5, "data/x.txt") ==
        "point P1.5 at 153,010 mm, 5 iterations, data/x.txt");
  CHECK(fmt("[%*.*f] [%-8.2f] %zu %g %e %%", 9, 3, -2.5, 1.25, std::size_t(12), 1e-5, 12.5) ==
        "[   -2,500] [1,25    ] 12 1e-05 1,250000e+01 %");
  CHECK(fmt("%s%lld° %02lld′", "-", 30LL, 4LL) == "-30° 04′");
  const std::string long_text(600, 'a');
  CHECK(fmt("%s %.1f", long_text.c_str(), 0.5) == long_text + " 0,5");  // beyond 256 bytes
  CHECK(resect::comma_text("converged (|dX| <= 0.001 m), point A.b") ==
        "converged (|dX| <= 0,001 m), point A.b");
  CHECK(resect::dms(30.0802019) == "30° 04′ 48,73″");
  std::ostringstream os;
  {
    resect::Row row(os);
    row.text("P.1", 4).num(-104.09, 10, 3).end();
    row.text("P2", 4).num(0.5, 6, 1).end();
    CHECK(os.str().empty());  // written in blocks: the second line not yet ended the block
  }                           // ... the rest when the Row goes
  CHECK(os.str() == "P.1    -104,090\nP2      0,5\n");  // "%-4s" then " %10.3f"
}

TEST_CASE("a Row writes its lines in blocks of 64 KiB, in order, and the rest on flush()",
          "[cli]") {
  std::ostringstream os;
  std::string want;
  resect::Row row(os);
  std::size_t written = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::string id = "P" + std::to_string(i);
    row.text(id, 8).num(i * 0.25, 10, 2).end();
    char line[64];
    std::snprintf(line, sizeof line, "%-8s %10.2f\n", id.c_str(), i * 0.25);
    want += line;
    const auto now = std::size_t(os.tellp());
    if (now != written) {  // a block went out: at least 64 KiB more, the lines ended so far
      CHECK(now - written >= 65536);
      CHECK(now == want.size());
      written = now;
    }
  }
  CHECK(written > 0);
  CHECK(written < want.size());
  row.flush();
  CHECK(os.str() == want);
}

TEST_CASE("angles: degrees, gon, radians, degrees-minutes-seconds", "[cli]") {
  const double kappa = resection::deg_to_rad(30.0802019);
  CHECK(resect::angle_text(kappa, 7) == "30.0802019°");
  CHECK(resect::dms(-0.0000001) == "0° 00′ 00.00″");   // no "-0"
  CHECK(resect::dms(59.9999999) == "60° 00′ 00.00″");  // the seconds carry over
  CHECK(resect::dms(-0.5, 1) == "-0° 30′ 00.0″");
  resect::Style s;
  s.angles = resect::Style::Angles::gon;
  {
    StyleScope scope(s);
    CHECK(resect::angle_number(resection::pi<double>() / 2) == Approx(100).epsilon(1e-15));
    CHECK(resect::angle_text(kappa, 7) == "33.4224466 gon");  // 30.0802019 · 400/360
    CHECK(std::string(resect::angle_unit()) == "gon");
  }
  s.angles = resect::Style::Angles::rad;
  {
    StyleScope scope(s);
    CHECK(resect::angle_text(kappa, 7) == "0.524998563 rad");  // two more decimals
  }
  s.angles = resect::Style::Angles::dms;
  {
    StyleScope scope(s);
    CHECK(resect::angle_text(kappa, 7) == "30° 04′ 48.727″");
    CHECK(resect::angle_field(kappa, 18, 7) == "   30° 04′ 48.727″");  // width in characters
  }
}

TEST_CASE("plot: XML escaping and the scale bar's length", "[cli]") {
  CHECK(resect::xml_escape("a<b&\"c'd>\x01") == "a&lt;b&amp;&quot;c&apos;d&gt;");
  CHECK(resect::nice_below(0.37) == Approx(0.2));
  CHECK(resect::nice_below(7.0) == Approx(5.0));
  CHECK(resect::nice_below(1.0) == Approx(1.0));
  CHECK(resect::nice_below(0.002) == Approx(0.002));
  resect::Style comma;
  comma.decimal_comma = true;
  StyleScope scope(comma);
  CHECK(resect::svg_num(12.345) == "12.35");  // SVG coordinates keep the point
}

TEST_CASE("Row::num writes what printf's \" %W.Pf\" writes, with either decimal separator",
          "[cli]") {
  // printf is the reference (correctly rounded by glibc); widths narrower and wider than the
  // number, values on both sides of the fast path (|v|·10^p < 10⁹), ties and non-finite values.
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-6, 11);
  std::vector<double> values = {0.0,         -0.0,  0.5, -2.5,     0.125,    -0.0001,
                                999999999.5, 1e300, NAN, INFINITY, -INFINITY};
  for (int i = 0; i < kRandomValues; ++i)
    values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  int checked = 0;
  for (const bool decimal_comma : {false, true}) {
    resect::Style style;
    style.decimal_comma = decimal_comma;
    StyleScope scope(style);
    for (const double v : values)
      for (const int width : {1, 6, 10, 14, 40, 41, 70})
        for (const int p : {0, 2, 3, 4, 8}) {
          std::ostringstream os;
          resect::Row row(os);
          row.num(v, width, p).end();
          row.flush();
          char want[512];
          std::snprintf(want, sizeof want, " %*.*f\n", width, p, v);
          if (decimal_comma)
            for (char* c = want; *c != 0; ++c)
              if (*c == '.') *c = ',';
          if (os.str() != want)
            FAIL("v = " << v << ", width " << width << ", p = " << p << ": '" << os.str()
                        << "' != '" << want << "'");
          ++checked;
        }
  }
  CHECK(checked == 2 * (kRandomValues + 11) * 7 * 5);  // the 11 chosen values, then the random ones
}

namespace {
// Row::num<W, P>(v) against printf's " %W.Pf"; the number of mismatches (each one reported).
template <int W, int P>
int num_mismatches(const std::vector<double>& values, bool decimal_comma) {
  int bad = 0;
  for (const double v : values) {
    std::ostringstream os;
    {
      resect::Row row(os);
      row.num<W, P>(v).end();
    }
    char want[512];
    std::snprintf(want, sizeof want, " %*.*f\n", W, P, v);
    if (decimal_comma)
      for (char* c = want; *c != 0; ++c)
        if (*c == '.') *c = ',';
    if (os.str() != want) {
      ++bad;
      UNSCOPED_INFO("num<" << W << ", " << P << ">(" << v << "): '" << os.str() << "' != '" << want
                           << "'");
    }
  }
  return bad;
}
}  // namespace

TEST_CASE("Row::num<W, P> (compile-time width and precision) writes what printf writes", "[cli]") {
  // The widths and precisions of the per-point tables and the ends of the range, over the
  // values of the run-time test above: magnitudes on both sides of the fast path, ties, signed
  // zeros, non-finite values.
  std::mt19937_64 rng(2028);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-6, 11);
  std::vector<double> values = {0.0,   -0.0, 0.5,      -2.5, 0.125,    -0.0001,  0.0005,
                                1e300, -1e9, 999999.5, NAN,  INFINITY, -INFINITY};
  for (int i = 0; i < kRandomValues; ++i)
    values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  for (const bool decimal_comma : {false, true}) {
    resect::Style style;
    style.decimal_comma = decimal_comma;
    StyleScope scope(style);
    CHECK(num_mismatches<6, 3>(values, decimal_comma) == 0);
    CHECK(num_mismatches<8, 3>(values, decimal_comma) == 0);
    CHECK(num_mismatches<8, 2>(values, decimal_comma) == 0);
    CHECK(num_mismatches<8, 4>(values, decimal_comma) == 0);
    CHECK(num_mismatches<9, 4>(values, decimal_comma) == 0);
    CHECK(num_mismatches<9, 3>(values, decimal_comma) == 0);
    CHECK(num_mismatches<10, 3>(values, decimal_comma) == 0);
    CHECK(num_mismatches<10, 4>(values, decimal_comma) == 0);
    CHECK(num_mismatches<1, 0>(values, decimal_comma) == 0);
    CHECK(num_mismatches<40, 8>(values, decimal_comma) == 0);
  }
}

TEST_CASE("fixed_chars writes what std::to_chars writes (fixed, 0-8 decimals)", "[cli]") {
  // The reference is the standard library's correctly rounded conversion; the values cover
  // every magnitude the fast path takes and leaves, exact ties (0.125, 2.5) and values one ulp
  // beside them, negative zero and tiny negatives ("-0.000"), and non-finite values.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  std::vector<double> values = {0.0,        -0.0,   0.5,      -0.5,      2.5,         0.125,
                                1.0005,     0.0125, -0.0001,  1e9,       999999999.5, 1e-9,
                                123456.789, NAN,    INFINITY, -INFINITY, 1e300,       -1e300};
  for (int i = 0; i < 5 * kRandomValues / 2; ++i)
    values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  for (int p = 0; p <= 8; ++p)
    for (int d = 0; d < 2000; ++d) {  // ties k/10^p + 5/10^(p+1) and their neighbours
      const double t = (double(d) + 0.5) / std::pow(10.0, p);
      values.push_back(t);
      values.push_back(std::nextafter(t, 0.0));
      values.push_back(std::nextafter(t, 1e9));
    }
  int checked = 0;
  for (double v : values)
    for (int p = 0; p <= 8; ++p) {
      char a[400], b[400];
      const auto ra = resect::fixed_chars(a, a + sizeof a, v, p);
      const auto rb = std::to_chars(b, b + sizeof b, v, std::chars_format::fixed, p);
      REQUIRE(ra.ec == rb.ec);
      const std::string sa(a, ra.ptr), sb(b, rb.ptr);
      if (sa != sb) FAIL("v = " << v << ", p = " << p << ": " << sa << " != " << sb);
      ++checked;
    }
  CHECK(checked > 500000);
  char small[4];  // too short: the same error as to_chars
  CHECK(resect::fixed_chars(small, small + sizeof small, 123.456, 3).ec ==
        std::errc::value_too_large);
}
