#pragma once
// The JSON report of resect (docs/cli.md lists its keys): positions in metres, photo
// coordinates and residuals in millimetres (and pixels where the input is in pixels), angles in
// degrees, covariances in m² and rad².

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <resection/io.hpp>
#include <resection/resection.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "colmap_pose.hpp"
#include "outcome.hpp"

namespace resect {

/// A parameter value in the JSON's units: metres for positions, degrees for angles.
inline double report_units(int i, double v) {
  return i < 3 ? v : resection::rad_to_deg(v);
}

/// A matrix as an array of rows.
template <typename Derived>
nlohmann::ordered_json rows_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(m(i, k));
    a.push_back(row);
  }
  return a;
}

/// A 6-vector as {"X0": .., ...} in report units (m, degrees).
inline nlohmann::ordered_json eop_json(const resection::Vector6<double>& v) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int i = 0; i < 6; ++i) j[resection::eop_names[std::size_t(i)]] = report_units(i, v(i));
  return j;
}

/// COLMAP's pose as JSON: {"qvec": [w, x, y, z], "tvec": [x, y, z]}.
inline nlohmann::ordered_json colmap_pose_json(const resection::ColmapPose<double>& p) {
  return {{"qvec", {p.qvec.w(), p.qvec.x(), p.qvec.y(), p.qvec.z()}},
          {"tvec", {p.tvec(0), p.tvec(1), p.tvec(2)}}};
}

/// The orientation in other conventions (conventions.hpp): M (object → image, rows), its unit
/// quaternion (w, x, y, z; w ≥ 0), OpenCV's rvec [rad] / tvec [m] and heading/pitch/roll
/// [degrees], each with its a-posteriori and a-priori covariance (rad², m²) carried over by the
/// Jacobian of the conversion.
inline nlohmann::ordered_json rotation_json(const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& e = r.estimate;
  const auto& p = r.precision;
  const auto q = resection::quaternion_of(e);
  const auto cv = resection::to_opencv(e);
  const bool post = p.covariance.allFinite();  // a posteriori: undefined without redundancy
  json quat = {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
  quat["covariance"] =
      post ? rows_json(resection::quaternion_covariance(e, p.covariance)) : json(nullptr);
  quat["covariance_apriori"] = rows_json(resection::quaternion_covariance(e, p.covariance_apriori));
  json opencv = {{"rvec", {cv.rvec(0), cv.rvec(1), cv.rvec(2)}},
                 {"tvec", {cv.tvec(0), cv.tvec(1), cv.tvec(2)}},
                 {"order", "rvec_x rvec_y rvec_z tvec_x tvec_y tvec_z"}};
  opencv["covariance"] =
      post ? rows_json(resection::opencv_covariance(e, p.covariance)) : json(nullptr);
  opencv["covariance_apriori"] = rows_json(resection::opencv_covariance(e, p.covariance_apriori));
  const auto h = resection::heading_pitch_roll(e);
  const Eigen::Matrix3d ch = resection::heading_pitch_roll_covariance(e, p.covariance);
  json hpr = {{"heading", resection::rad_to_deg(h.heading)},
              {"pitch", resection::rad_to_deg(h.pitch)},
              {"roll", resection::rad_to_deg(h.roll)}};
  hpr["std"] = post ? json{{"heading", resection::rad_to_deg(std::sqrt(ch(0, 0)))},
                           {"pitch", resection::rad_to_deg(std::sqrt(ch(1, 1)))},
                           {"roll", resection::rad_to_deg(std::sqrt(ch(2, 2)))}}
                    : json(nullptr);
  hpr["covariance"] = post ? rows_json(ch) : json(nullptr);
  hpr["covariance_apriori"] =
      rows_json(resection::heading_pitch_roll_covariance(e, p.covariance_apriori));
  hpr["definition"] =
      "degrees; R_nb = P*M^T*P = Rz(heading)*Ry(pitch)*Rx(roll), body frame x forward = image +y, "
      "y right = image +x, z down = viewing direction; navigation frame north-east-down with the "
      "ground frame taken as east-north-up; P = [[0,1,0],[1,0,0],[0,0,-1]]; covariances in rad^2";
  json colmap = colmap_pose_json(resection::to_colmap(e));
  colmap["order"] = "qw qx qy qz tx ty tz";
  colmap["covariance"] =
      post ? rows_json(resection::colmap_covariance(e, p.covariance)) : json(nullptr);
  colmap["covariance_apriori"] = rows_json(resection::colmap_covariance(e, p.covariance_apriori));
  return json{{"M", rows_json(resection::rotation_matrix(e.omega, e.phi, e.kappa))},
              {"quaternion", quat},
              {"opencv", opencv},
              {"colmap", colmap},
              {"heading_pitch_roll", hpr}};
}

/// The image of a COLMAP model (--colmap): its id, the pose the model stored (qvec, tvec) and
/// how far the adjustment moved it (colmap_pose.hpp); null for an observation file.
inline nlohmann::ordered_json colmap_image_json(const resection::ObservationFile& data,
                                                const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  if (!data.colmap_image_id) return json(nullptr);
  // an identity pose is none (colmap_images())
  const json stored =
      data.approximation ? colmap_pose_json(resection::to_colmap(*data.approximation)) : json();
  const StoredDifference d = difference_from_stored(data, r);
  return json{{"image_id", *data.colmap_image_id},
              {"stored", stored},
              {"difference", d.known() ? json{{"position", d.position},
                                              {"rotation", resection::rad_to_deg(d.rotation)}}
                                       : json(nullptr)}};
}

/// A camera model as OpenCV takes it (camera_models.hpp: OpenCvIntrinsics): K, and distCoeffs
/// (or the fisheye module's D); null when OpenCV has no such model.
inline nlohmann::ordered_json opencv_camera_json(const resection::CameraModel& cam) {
  using json = nlohmann::ordered_json;
  const auto o = cam.opencv();
  if (!o.ok) return json(nullptr);
  return json{{"K", rows_json(o.K)},
              {o.fisheye ? "D" : "dist", o.dist},
              {"function", o.fisheye ? "cv::fisheye::projectPoints" : "cv::projectPoints"}};
}

/// The version of the JSON report's layout (docs/cli.md): raised whenever a key changes its
/// meaning or is removed (adding a key keeps it).
inline constexpr int kJsonSchemaVersion = 2;

/// What every JSON object of an image begins with: "schema_version", "file" (as given on the
/// command line) and "image" (the image's name in a file of several, else null).
inline nlohmann::ordered_json json_head(const std::string& file, const std::string& image) {
  nlohmann::ordered_json j;
  j["schema_version"] = kJsonSchemaVersion;
  j["file"] = file;
  j["image"] = image.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(image);
  return j;
}

/// The object of an image that has no report (unreadable, refused, not simulated): json_head(),
/// `mode` when given ("simulate"), then `status`, `usable: false` and the error.
inline nlohmann::ordered_json error_json(const std::string& file, const std::string& image,
                                         const char* mode, const std::string& status,
                                         const std::string& error) {
  nlohmann::ordered_json j = json_head(file, image);
  if (mode != nullptr) j["mode"] = mode;
  j["status"] = status;
  j["usable"] = false;
  j["error"] = error;
  return j;
}

/// The units of the report's numbers.
inline nlohmann::ordered_json units_json() {
  return {{"ground", "m"},
          {"photo", "mm (x right, y up; with `image`, from the image centre)"},
          {"pixels",
           "px (column right, row down; (0, 0) the outer corner of the first pixel, "
           "whose centre is (0.5, 0.5)): the *_px keys, col and row, with `image`"},
          {"angles", "degrees"},
          {"covariance", "m, rad (in the order of its parameters)"},
          {"distortion",
           "K1 mm^-2, K2 mm^-4, K3 mm^-6, P1 P2 mm^-1, B1 B2 1; a camera model's fy/fx and "
           "coefficients 1, FOV's omega rad"}};
}

/// The input, the start and the iterations: "status" to "history".
inline void add_run_json(nlohmann::ordered_json& j, const std::string& name,
                         const resection::ObservationFile& data,
                         const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& pb = data.problem;
  j["units"] = units_json();
  if (data.colmap_image_id) j["units"]["ground"] = "the COLMAP model's units (m in the text)";
  j["status"] = resection::to_string(r.status);
  j["message"] = r.message;
  j["usable"] = r.usable();
  j["input"] = {{"file", name},
                {"f", pb.interior.f},
                {"x0", pb.interior.x0},
                {"y0", pb.interior.y0},
                {"sigma", pb.sigma_given ? json::array({pb.image_sigma(0), pb.image_sigma(1)})
                                         : json(nullptr)}};
  const auto& grid = data.pixels;
  j["input"]["image"] =
      grid
          ? json{{"width", grid->width}, {"height", grid->height}, {"pixel_size", grid->pixel_size}}
          : json(nullptr);
  j["input"]["sigma_px"] = pb.sigma_given && grid
                               ? json::array({pb.image_sigma(0) / grid->pixel_size,
                                              pb.image_sigma(1) / grid->pixel_size})
                               : json(nullptr);
  j["input"]["camera"] =
      data.camera ? json{{"model", data.camera->info->name},
                         {"params", data.camera->params},
                         {"pixel_centre_of_top_left",
                          data.camera->info->convention == resection::PixelConvention::colmap
                              ? json::array({0.5, 0.5})
                              : json::array({0.0, 0.0})},
                         {"opencv", opencv_camera_json(*data.camera)}}
                  : json(nullptr);
  j["relative_precision"] = r.relative_precision;
  j["approximation"] =
      data.approximation ? eop_json(data.approximation->to_vector()) : json(nullptr);
  j["approximation_source"] = resection::to_string(r.approximation_source);
  j["start"] = r.approximation.to_vector().allFinite() ? eop_json(r.approximation.to_vector())
                                                       : json(nullptr);
  j["iterations"] = r.iterations;
  json hist = json::array();
  for (const auto& it : r.history)
    hist.push_back({{"iteration", it.number},
                    {"correction", eop_json(it.correction)},
                    {"vtpv_before", it.vtpv_before},
                    {"vtpv_after", it.vtpv_after}});
  j["history"] = hist;
}

/// The estimate and its precision, "eop" to "correlation_all": when the adjustment converged
/// (usable, or not usable for the reason "status" gives: Solution::has_estimate()); otherwise
/// null, with the iterate where the solver stopped in "last_iterate" (never to be taken as an
/// answer).
inline void add_estimate_json(nlohmann::ordered_json& j, const resection::Problem<double>& pb,
                              const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& p = r.precision;
  const bool ok = r.has_estimate();
  j["eop"] = ok ? eop_json(r.estimate.to_vector()) : json(nullptr);
  j["last_iterate"] = ok ? json(nullptr) : eop_json(r.estimate.to_vector());
  j["std"] = ok ? eop_json(p.std_dev) : json(nullptr);
  j["std_apriori"] = ok ? eop_json(p.std_dev_apriori) : json(nullptr);
  j["sigma0_squared"] = ok ? json(p.sigma0_squared) : json(nullptr);
  j["redundancy"] = p.redundancy;
  j["num_observations"] = r.num_observations;
  j["num_parameters"] = r.num_parameters;
  j["vtpv"] = ok ? json(p.vtpv) : json(nullptr);
  j["rcond"] = r.rcond;
  j["covariance"] = ok && p.covariance.allFinite() ? rows_json(p.covariance) : json(nullptr);
  j["covariance_apriori"] = ok ? rows_json(p.covariance_apriori) : json(nullptr);
  j["correlation"] = ok ? rows_json(p.correlation) : json(nullptr);
  j["rotation"] = ok ? rotation_json(r) : json(nullptr);
  json alternatives = json::array();
  for (const auto& alt : r.alternatives)
    alternatives.push_back({{"eop", eop_json(alt.eop.to_vector())}, {"vtpv", alt.vtpv}});
  j["alternatives"] = alternatives;
  j["notes"] = r.notes;
  // Interior orientation as used (adjusted when estimated), and the estimated ones' std devs.
  const auto iov = r.interior.to_vector();
  json iop = json::object(), std_iop = json::object();
  for (int k = 0; k < resection::kNumIop; ++k) {
    if (!pb.interior.has(k)) continue;  // a camera model's: f x0 y0 and its own
    iop[pb.interior.name(k)] = iov(k);
    if (pb.estimate[std::size_t(k)])
      std_iop[pb.interior.name(k)] = ok ? json(r.iop_std_dev(k)) : json(nullptr);
  }
  j["iop"] = iop;
  j["std_iop"] = std_iop;
  json names = json::array();
  for (int a : r.parameter_index) names.push_back(resection::theta_name(a, pb.interior));
  j["parameters"] = names;
  const auto all = [ok](const Eigen::MatrixXd& m) {
    return ok && m.size() > 0 && m.allFinite() ? rows_json(m) : json(nullptr);
  };
  j["covariance_all"] = all(r.parameters.covariance);
  j["correlation_all"] = all(r.parameters.correlation);
}

/// The check points' differences and their RMS; null without check points.
inline nlohmann::ordered_json check_points_json(const resection::ObservationFile& data,
                                                const resection::Report<double>& r) {
  using json = nlohmann::ordered_json;
  const auto& pb = data.problem;
  if (pb.check_points.empty()) return nullptr;
  const bool ok = r.usable();
  json cps = json::array();
  for (const auto& c : r.check_points) {
    json o = {
        {"id", pb.check_points[c.index].id}, {"dx", c.difference(0)}, {"dy", c.difference(1)}};
    if (data.pixels) {
      const Eigen::Vector2d px = data.pixels->pixel_difference(c.difference);
      o["dx_px"] = px(0);
      o["dy_px"] = px(1);
    }
    cps.push_back(std::move(o));
  }
  return {{"rms_x", ok ? json(r.check_rms(0)) : json(nullptr)},
          {"rms_y", ok ? json(r.check_rms(1)) : json(nullptr)},
          {"points", cps}};
}

/// The priors' residuals (m, degrees) and their test: "prior_residuals", "prior_test".
inline void add_priors_json(nlohmann::ordered_json& j, const resection::Problem<double>& pb,
                            const resection::Report<double>& r,
                            const resection::Quality<double>& q) {
  using json = nlohmann::ordered_json;
  if (resection::num_priors(pb) == 0) {
    j["prior_residuals"] = nullptr;
    j["prior_test"] = nullptr;
    return;
  }
  json pr = json::object(), w = json::object();
  for (int k = 0; k < 6; ++k) {
    const bool has = resection::has_prior(pb, k) && r.usable();
    pr[resection::eop_names[std::size_t(k)]] =
        has ? json(report_units(k, r.prior_residuals(k))) : json(nullptr);
    w[resection::eop_names[std::size_t(k)]] =
        has && q.computed ? json(q.prior.w(k)) : json(nullptr);
  }
  j["prior_residuals"] = pr;
  j["prior_test"] = q.computed && q.prior.defined ? json{{"statistic", q.prior.statistic},
                                                         {"dof", q.prior.dof},
                                                         {"critical", q.prior.critical},
                                                         {"passed", q.prior.passed},
                                                         {"w", w}}
                                                  : json(nullptr);
}

/// The global test, the test of the observations and the high correlations (null when the
/// quality was not computed).
inline void add_tests_json(nlohmann::ordered_json& j, const resection::Quality<double>& q,
                           const resection::InteriorOrientation<double>& io) {
  using json = nlohmann::ordered_json;
  if (!q.computed) {
    j["global_test"] = nullptr;
    j["test"] = nullptr;
    j["high_correlations"] = nullptr;
    return;
  }
  j["global_test"] = {{"statistic", q.global.statistic},
                      {"dof", q.global.dof},
                      {"lower", q.global.lower},
                      {"upper", q.global.upper},
                      {"alpha", q.global.alpha},
                      // not made (zero redundancy, relative precision): neither passed nor failed
                      {"passed", q.global.defined ? json(q.global.passed) : json(nullptr)},
                      {"defined", q.global.defined},
                      {"relative", q.global.relative}};
  j["test"] = {{"statistic", q.tau_test ? "tau" : "w"},
               {"critical", q.critical},
               {"alpha0", q.alpha0},
               {"beta", q.beta},
               {"delta0", q.delta0}};
  json flags = json::array();
  for (const auto& f : q.high_correlations)
    flags.push_back({{"parameters", json::array({resection::theta_name(f.i, io),
                                                 resection::theta_name(f.j, io)})},
                     {"rho", f.rho},
                     {"why", f.why}});
  j["high_correlations"] = flags;
}

/// Data snooping or robust estimation ("screening", only then) and the points it rejected.
inline void add_screening_json(nlohmann::ordered_json& j, const Outcome& out) {
  using json = nlohmann::ordered_json;
  const auto& sc = out.screening;
  if (out.mode != Outcome::Mode::plain) {
    j["screening"] = {
        {"method", out.mode == Outcome::Mode::snooping
                       ? std::string("snooping")
                       : std::string("robust_") + resection::to_string(out.robust.function)},
        {"message", sc.message},
        {"refused", sc.refused},
        {"rounds", sc.rounds},
        {"from_consensus", sc.from_consensus},
        {"settled", sc.settled}};
  }
  // the statistic each point was removed by: v/σ against the consensus pose, or the test's
  const char* test = out.mode == Outcome::Mode::snooping && sc.quality.tau_test ? "tau" : "w";
  json rejected = json::array();
  for (const auto& rej : sc.rejected)
    rejected.push_back({{"id", rej.id},
                        {"coordinate", rej.coordinate == 0 ? "x" : "y"},
                        {"w", rej.statistic},
                        {"by", rej.by_consensus ? "consensus" : "test"},
                        {"statistic", rej.by_consensus ? "v/sigma" : test}});
  j["rejected"] = rejected;
}

/// JSON keys of a weighted ground point's adjusted coordinates, residuals and std devs.
inline const char* const kAdjustedKeys[3] = {"X_adjusted", "Y_adjusted", "Z_adjusted"};
inline const char* const kResidualKeys[3] = {"vX", "vY", "vZ"};
inline const char* const kStdKeys[3] = {"sX", "sY", "sZ"};

/// Where PointsJson writes a point: into an nlohmann object (DomSink, the plain reference) or
/// straight into text (TextSink). Building each of 10⁶ points as an nlohmann object and dumping
/// it took 6× the time of the text report; writing the text directly takes about twice that.
/// The two agree to the byte (the test "TextSink writes what nlohmann writes").
class DomSink {
 public:
  using json = nlohmann::ordered_json;
  void number(const char* key, double v) { j_[key] = v; }
  void integer(const char* key, long long v) { j_[key] = v; }
  void boolean(const char* key, bool v) { j_[key] = v; }
  void null(const char* key) { j_[key] = nullptr; }
  void text(const char* key, const std::string& v) { j_[key] = v; }
  /// A nested object under `key`, written by f(sink).
  template <class F>
  void object(const char* key, F&& f) {
    DomSink inner;
    f(inner);
    j_[key] = std::move(inner.j_);
  }
  const json& result() const { return j_; }

 private:
  json j_ = json::object();
};

/// A JSON object written as text into `out`, key by key, as nlohmann's dump() would write it:
/// `indent` spaces per level (< 0: one line), the object at nesting level `depth`; numbers by
/// nlohmann's own shortest round-trip formatting (non-finite: null).
class TextSink {
 public:
  TextSink(std::string& out, int indent, int depth) : out_(out), indent_(indent), depth_(depth) {
    out_ += '{';
  }
  void number(const char* key, double v) {
    this->key(key);
    if (!std::isfinite(v)) {
      out_ += "null";
      return;
    }
    char digits[64];
    out_.append(digits, nlohmann::detail::to_chars(digits, digits + sizeof digits, v));
  }
  void integer(const char* key, long long v) {
    this->key(key);
    out_ += std::to_string(v);
  }
  void boolean(const char* key, bool v) {
    this->key(key);
    out_ += v ? "true" : "false";
  }
  void null(const char* key) {
    this->key(key);
    out_ += "null";
  }
  void text(const char* key, const std::string& v) {
    this->key(key);
    quoted(v);
  }
  template <class F>
  void object(const char* key, F&& f) {
    this->key(key);
    TextSink inner(out_, indent_, depth_ + 1);
    f(inner);
    inner.close();
  }
  /// The closing brace (on its own line when pretty and not empty).
  void close() {
    if (!first_) newline(depth_);
    out_ += '}';
  }

 private:
  void newline(int depth) {
    if (indent_ < 0) return;
    out_ += '\n';
    out_.append(std::size_t(depth * indent_), ' ');
  }
  /// The key's separator, line and name (the keys are ASCII names: nothing to escape).
  void key(const char* k) {
    if (!first_) out_ += ',';
    first_ = false;
    newline(depth_ + 1);
    out_ += '"';
    out_ += k;
    out_ += indent_ < 0 ? "\":" : "\": ";
  }
  /// A JSON string as nlohmann writes it (UTF-8 as is; ids and names are valid UTF-8).
  void quoted(std::string_view v) {
    out_ += '"';
    for (const char c : v) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (u < 0x20) {
        const char* const named[] = {"\\b", "\\t", "\\n", nullptr, "\\f", "\\r"};
        const char* e = u >= 8 && u <= 13 ? named[u - 8] : nullptr;
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\u%04x", u);
        out_ += e != nullptr ? e : hex;
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }

  std::string& out_;
  int indent_;
  int depth_;
  bool first_ = true;
};

/// The "points" array: every input point with what the final adjustment says of it, written
/// into a sink (DomSink, TextSink) one point at a time.
class PointsJson {
 public:
  PointsJson(const resection::ObservationFile& data, const Outcome& out)
      : data_(data),
        out_(out),
        r_(out.screening.report),
        ok_(r_.usable()),
        has_v_(r_.has_estimate()),
        idx_(final_index(out, data.problem.points.size())),
        records_(data, out),
        cam_(r_.estimate, r_.interior),
        ground_of_(final_problem_of(data, out).points.size(), -1) {
    for (std::size_t gi = 0; gi < r_.ground.size(); ++gi)
      if (r_.ground[gi].index < ground_of_.size())
        ground_of_[r_.ground[gi].index] = std::ptrdiff_t(gi);
  }

  /// The number of points: control, check and off.
  std::size_t size() const {
    return data_.problem.points.size() + data_.problem.check_points.size() +
           data_.off_points.size();
  }

  /// Point k (control points first, then the check and off points with their use; their
  /// differences are under "check_points") into `sink`.
  template <class Sink>
  void write(std::size_t k, Sink& sink) const {
    const auto& pb = data_.problem;
    if (k < pb.points.size()) return control(k, sink);
    k -= pb.points.size();
    const bool check = k < pb.check_points.size();
    const auto& pt = check ? pb.check_points[k] : data_.off_points[k - pb.check_points.size()];
    position(pt, sink);
    sink.boolean("used", false);
    sink.text("use", check ? "check" : "off");
  }

 private:
  template <class Sink>
  static void position(const resection::ControlPoint<double>& pt, Sink& sink) {
    sink.text("id", pt.id);
    sink.integer("line", pt.line);
    sink.number("x", pt.image(0));
    sink.number("y", pt.image(1));
    sink.number("X", pt.ground(0));
    sink.number("Y", pt.ground(1));
    sink.number("Z", pt.ground(2));
  }

  /// Input control point i; k = its index in the final adjustment when it was kept.
  template <class Sink>
  void control(std::size_t i, Sink& sink) const {
    position(data_.problem.points[i], sink);
    const bool kept = idx_[i] >= 0;
    sink.boolean("used", kept);
    sink.text("use", "control");
    const std::size_t k = std::size_t(idx_[i]);
    if (data_.pixels) {  // the observed column and row, v (a removed point's misclosure) in px
      const auto& pt = data_.problem.points[i];
      const Eigen::Vector2d c = data_.pixels->pixel(pt.image);
      sink.number("col", c(0));
      sink.number("row", c(1));
      const bool has_v = has_v_ && (!kept || k < r_.residuals.size());
      if (has_v) {
        const Eigen::Vector2d px = data_.pixels->pixel_difference(
            kept ? r_.residuals[k] : Eigen::Vector2d(cam_(pt.ground) - pt.image));
        sink.number("vx_px", px(0));
        sink.number("vy_px", px(1));
      } else {
        sink.null("vx_px");
        sink.null("vy_px");
      }
    }
    if (ok_ && kept && k < ground_of_.size() && ground_of_[k] >= 0) {
      const auto& g = r_.ground[std::size_t(ground_of_[k])];
      const std::pair<const char* const*, const Eigen::Vector3d*> fields[] = {
          {kAdjustedKeys, &g.adjusted}, {kResidualKeys, &g.residual}, {kStdKeys, &g.std_dev}};
      for (const auto& [keys, value] : fields)
        for (int c = 0; c < 3; ++c) sink.number(keys[c], (*value)(c));
    }
    add_residuals(sink, i, kept, k);
    add_tests(sink, kept, k);
    if (out_.mode == Outcome::Mode::robust) {
      if (out_.screening.weights.empty())
        sink.null("weight");
      else
        sink.number("weight", out_.screening.weights[i]);
    }
  }

  /// v = F(Xa) − Lb and the adjusted photo coordinates; for a removed point its misclosure
  /// against the final orientation. Also of a converged estimate that is not usable: its
  /// residuals show why (the status says not to use them).
  template <class Sink>
  void add_residuals(Sink& sink, std::size_t i, bool kept, std::size_t k) const {
    if (has_v_ && kept && k < r_.residuals.size()) {
      const auto adjusted = r_.adjusted_observation(final_problem_of(data_, out_), k);
      sink.number("vx", r_.residuals[k](0));
      sink.number("vy", r_.residuals[k](1));
      sink.number("x_adjusted", adjusted(0));
      sink.number("y_adjusted", adjusted(1));
    } else if (has_v_) {
      const auto& pt = data_.problem.points[i];
      const Eigen::Vector2d v = cam_(pt.ground) - pt.image;
      sink.number("vx", v(0));
      sink.number("vy", v(1));
      sink.null("x_adjusted");
      sink.null("y_adjusted");
    } else {
      for (const char* key : {"vx", "vy", "x_adjusted", "y_adjusted"}) sink.null(key);
    }
  }

  /// Redundancy numbers, test statistics, MDB and external reliability of a kept point.
  template <class Sink>
  void add_tests(Sink& sink, bool kept, std::size_t k) const {
    if (!out_.screening.quality.computed || !kept) {
      for (const char* key : {"r_x", "r_y", "w_x", "w_y", "tau_x", "tau_y", "mdb_x", "mdb_y",
                              "external_x", "external_y", "external_max", "flagged"})
        sink.null(key);
      if (data_.pixels) sink.null("mdb_x_px"), sink.null("mdb_y_px");
      return;
    }
    const auto pq = records_[k];
    sink.number("r_x", pq.redundancy(0));
    sink.number("r_y", pq.redundancy(1));
    sink.number("w_x", pq.w(0));
    sink.number("w_y", pq.w(1));
    sink.number("tau_x", pq.tau(0));
    sink.number("tau_y", pq.tau(1));
    sink.number("mdb_x", pq.mdb(0));
    sink.number("mdb_y", pq.mdb(1));
    if (data_.pixels) {
      sink.number("mdb_x_px", pq.mdb(0) / data_.pixels->pixel_size);
      sink.number("mdb_y_px", pq.mdb(1) / data_.pixels->pixel_size);
    }
    for (int c = 0; c < 2; ++c)
      sink.object(c == 0 ? "external_x" : "external_y", [&](auto& inner) {
        for (int i = 0; i < 6; ++i)
          inner.number(resection::eop_names[std::size_t(i)], report_units(i, pq.external(i, c)));
      });
    sink.number("external_max", pq.external_max);
    sink.boolean("flagged", pq.flagged);
  }

  const resection::ObservationFile& data_;
  const Outcome& out_;
  const resection::Report<double>& r_;
  bool ok_;
  bool has_v_;  ///< a converged estimate (usable or not): its residuals are reported
  FinalIndex idx_;
  PointRecords records_;
  resection::Collinearity<double> cam_;
  /// For each point of the final adjustment, its entry in r.ground (−1: none).
  std::vector<std::ptrdiff_t> ground_of_;
};

/// j as JSON text (indent < 0: one line). Its strings are valid UTF-8 (file names pass through
/// displayable()); should one not be, its bad bytes become U+FFFD instead of an exception.
inline std::string json_text(const nlohmann::ordered_json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

/// Self-calibration: "interior_tests" (each estimated interior parameter against the value
/// given: q.interior) and "distortion_at_corner" (corner_distortion()); [] and null otherwise.
inline void add_interior_json(nlohmann::ordered_json& j, const resection::ObservationFile& data,
                              const resection::Report<double>& r,
                              const resection::Quality<double>& q) {
  using json = nlohmann::ordered_json;
  json tests = json::array();
  for (const auto& t : q.interior)
    tests.push_back({{"parameter", data.problem.interior.name(t.parameter)},
                     {"given", t.given},
                     {"estimate", t.estimate},
                     {"std", t.std_dev},
                     {"t", t.statistic},
                     {"critical", t.critical},
                     {"alpha", t.alpha},
                     {"significant", t.significant}});
  j["interior_tests"] = tests;
  // the adjusted interior orientation as the file's camera model (px, coefficients unitless)
  const bool camera = data.camera && data.pixels && r.has_estimate();
  const auto adjusted =
      camera ? std::optional(data.camera->with_interior(r.interior, *data.pixels)) : std::nullopt;
  j["camera_adjusted"] = adjusted ? json(adjusted->params) : json(nullptr);
  j["camera_adjusted_opencv"] = adjusted ? opencv_camera_json(*adjusted) : json(nullptr);
  // their σ̂ (a posteriori) and σ (a priori), null where held or not defined
  const auto std_json = [&](const Eigen::MatrixXd& covariance) {
    if (!camera) return json(nullptr);
    json a = json::array();
    for (const double s :
         data.camera->std_devs(r.parameter_index, covariance, r.interior, *data.pixels))
      a.push_back(std::isnan(s) ? json(nullptr) : json(s));
    return a;
  };
  j["std_camera_adjusted"] = std_json(r.parameters.covariance);
  j["std_camera_adjusted_apriori"] = std_json(r.parameters.covariance_apriori);
  const auto c = r.has_estimate() ? corner_distortion(data, r.interior) : std::nullopt;
  j["distortion_at_corner"] =
      c ? json{{"at", c->at_corner ? "image_corner" : "farthest_point"},
               {"r", c->fisheye ? json(nullptr) : json(c->radius)},
               {"magnitude", c->fisheye ? json(nullptr) : json(c->magnitude)},
               {"magnitude_px", data.pixels && !c->fisheye
                                    ? json(c->magnitude / data.pixels->pixel_size)
                                    : json(nullptr)},
               {"folds", c->folds}}
        : json(nullptr);
}

/// The JSON report of the input `name` without its "points" (docs/cli.md lists its keys),
/// after the keys `head` already holds (write_json_report() adds the points).
inline nlohmann::ordered_json json_report(const std::string& name, nlohmann::ordered_json head,
                                          const resection::ObservationFile& data,
                                          const Outcome& out) {
  nlohmann::ordered_json& j = head;
  const auto& r = out.screening.report;
  add_run_json(j, name, data, r);
  add_estimate_json(j, data.problem, r);
  j["colmap"] = colmap_image_json(data, r);
  add_interior_json(j, data, r, out.screening.quality);
  j["check_points"] = check_points_json(data, r);
  add_priors_json(j, data.problem, r, out.screening.quality);
  add_tests_json(j, out.screening.quality, data.problem.interior);
  add_screening_json(j, out);
  return head;
}

/// Writes the report `j` (json_report()) and then its "points", one point at a time
/// (TextSink): the JSON of 10⁶ points never exists as one object (that took 4.7 GB). The text
/// is that of json_text() of the whole object: indented by `indent`, or (indent < 0) on one
/// line.
inline void write_json_report(std::ostream& os, const nlohmann::ordered_json& j,
                              const resection::ObservationFile& data, const Outcome& out,
                              int indent) {
  std::string text = json_text(j, indent);
  const bool pretty = indent >= 0;
  text.resize(text.size() - (pretty ? 2 : 1));  // the closing brace (and the line feed before)
  const std::string outer = pretty ? "\n" + std::string(std::size_t(indent), ' ') : "";
  const std::string inner = pretty ? "\n" + std::string(std::size_t(2 * indent), ' ') : "";
  os << text << "," << outer << (pretty ? "\"points\": [" : "\"points\":[");
  const PointsJson points(data, out);
  std::string chunk;  // written 1 MiB at a time: a write per point cost a fifth of the time
  for (std::size_t k = 0; k < points.size(); ++k) {
    chunk += k > 0 ? "," : "";
    chunk += inner;
    TextSink sink(chunk, indent, 2);  // an element of "points": two levels deep
    points.write(k, sink);
    sink.close();
    if (chunk.size() > (std::size_t(1) << 20)) {
      os << chunk;
      chunk.clear();
    }
  }
  os << chunk;
  os << (points.size() > 0 ? outer : "") << "]" << (pretty ? "\n}" : "}");
}

}  // namespace resect
