// The Python module `resection` (python/resection/): numpy arrays into the library's views of
// the caller's arrays (Problem::arrays, read in place: no copy of a float64 array, whatever its
// strides), solves with the GIL released, results as numpy arrays.
//
// Units at this edge: photo coordinates and their σ in mm (pixels with `image=(W, H, ps)`),
// ground coordinates in m, angles in degrees; the covariances of the exterior orientation in
// m and degrees (m², m·°, °²). Solver failures are statuses; bad arguments raise ValueError, a
// file with an error resection.InputError.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <resection/batch.hpp>
#include <resection/colmap.hpp>
#include <resection/conventions.hpp>
#include <resection/io.hpp>
#include <resection/outliers.hpp>
#include <resection/parallel.hpp>
#include <resection/quality.hpp>
#include <resection/simulation.hpp>
#include <resection/solve.hpp>
#include <resection/version.hpp>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

using EO = resection::ExteriorOrientation<double>;
using Array = py::array_t<double, py::array::forcecast>;

PyObject* input_error = nullptr;  // resection.InputError (a ValueError)

/// Raises resection.InputError with the file, line and message of a reading error.
[[noreturn]] void raise_input_error(const resection::ReadError& e) {
  py::object type = py::reinterpret_borrow<py::object>(input_error);
  py::object exc = type(e.what());
  exc.attr("file") = e.file;
  exc.attr("line") = e.line;
  exc.attr("message") = e.message;
  PyErr_SetObject(input_error, exc.ptr());
  throw py::error_already_set();
}

/// ValueError unless `obj` holds real numbers: an array (or array-like) of floating-point or
/// integer dtype; booleans, complex numbers, dates and strings are refused, not converted.
/// Returns it as a float64 array: itself when it is one (any strides, not copied), else
/// converted once.
Array check_real(const py::handle& obj, const char* name) {
  const py::array a = py::array::ensure(obj);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " must be an array of numbers");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::value_error(std::string(name) + " must hold real numbers (float or int), not dtype " +
                          std::string(py::str(a.dtype())));
  return Array::ensure(a);
}

/// A float number from a Python argument (bool refused), or ValueError naming it.
double number(const py::handle& obj, const char* name) {
  if (py::isinstance<py::bool_>(obj) ||
      !(py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj) ||
        py::hasattr(obj, "__float__")) ||
      PyComplex_Check(obj.ptr()))
    throw py::type_error(std::string(name) + " must be a real number");
  const double v = PyFloat_AsDouble(obj.ptr());
  if (PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " must be a real number of a double's range");
  }
  return v;
}

/// An int from a Python argument (bool and float refused), or TypeError naming it.
int integer(const py::handle& obj, const char* name) {
  if (py::isinstance<py::bool_>(obj) || !py::isinstance<py::int_>(obj))
    throw py::type_error(std::string(name) + " must be an int");
  const long long v = PyLong_AsLongLong(obj.ptr());
  if (PyErr_Occurred() || v < -1000000000LL || v > 1000000000LL) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " is out of range");
  }
  return int(v);
}

/// A bool from a Python argument, or TypeError naming it.
bool boolean(const py::handle& obj, const char* name) {
  if (!py::isinstance<py::bool_>(obj))
    throw py::type_error(std::string(name) + " must be True or False");
  return obj.cast<bool>();
}

/// A float64 array of shape (n, cols) from any array-like: itself when it is float64 (any
/// strides: not copied), else converted once. ValueError on another shape.
Array rows_array(const py::handle& obj, py::ssize_t cols, const char* name) {
  if (obj.is_none()) throw py::type_error(std::string(name) + " is required");
  Array a = check_real(obj, name);
  if (cols == 1 && a.ndim() == 1) return a;
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw py::value_error(
        std::string(name) + " must have shape (n, " + std::to_string(cols) + "), not " +
        std::string(py::str(
            py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))));
  return a;
}

/// The library's view of the rows of a float64 array (its byte strides, numpy's).
template <int K>
resection::StridedRows<double, K> view(const Array& a) {
  return resection::StridedRows<double, K>(a.data(), std::size_t(a.shape(0)), a.strides(0),
                                           a.ndim() > 1 ? a.strides(1) : 8);
}

/// A problem of the module: the library's Problem, whose arrays view the numpy arrays kept
/// here (or records read from a file), the approximation and the pixel grid, if any.
struct PyProblem {
  resection::Problem<double> problem;
  std::optional<EO> approximation;
  std::optional<resection::PixelGrid> pixels;
  std::string name;
  Array image, ground, sigma;  // the arrays problem.arrays reads (kept alive)
  std::vector<std::string> ids;
  std::optional<resection::CameraModel> camera;  // the model the pixels are of, if any
  bool allow_upward_view = false;
};

/// σ [mm or px] of all photo coordinates: one number or (σx, σy).
Eigen::Vector2d sigma_pair(const py::handle& sigma) {
  const Array a = check_real(sigma, "sigma");
  if (!a || a.size() < 1 || a.size() > 2 || a.ndim() > 1)
    throw py::value_error("sigma must be a number, a pair (sx, sy) or an array (n, 2)");
  const double* v = a.data();
  return {v[0], a.size() == 2 ? v[1] : v[0]};
}

/// The approximation (X0, Y0, Z0 [m], omega, phi, kappa [degrees]).
EO approximation_of(const py::handle& approx) {
  const Array a = check_real(approx, "approx");
  if (!a || a.size() != 6)
    throw py::value_error("approx must be (X0, Y0, Z0, omega, phi, kappa) in m and degrees");
  const double* v = a.data();
  return EO::from_degrees(v[0], v[1], v[2], v[3], v[4], v[5]);
}

/// Photo coordinates in pixels converted once into mm (an (n, 2) array): (column, row) of the
/// grid, or of a camera model's convention.
Array pixels_to_mm(const Array& px, const resection::PixelGrid& grid,
                   const resection::CameraModel* camera) {
  const auto n = px.shape(0);
  Array mm({n, py::ssize_t(2)});
  auto in = px.unchecked<2>();
  auto out = mm.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Vector2d uv(in(i, 0), in(i, 1));
    const Eigen::Vector2d p = camera != nullptr ? camera->photo(grid, uv) : grid.photo(uv);
    out(i, 0) = p(0), out(i, 1) = p(1);
  }
  return mm;
}

/// A copy of an (n, 2) array times `factor` (σ in px → mm).
Array scaled(const Array& a, double factor) {
  Array out({a.shape(0), py::ssize_t(2)});
  auto in = a.unchecked<2>();
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    o(i, 0) = in(i, 0) * factor, o(i, 1) = in(i, 1) * factor;
  return out;
}

/// The pixel grid of `image=(W, H, pixel_size)` [px, px, mm]; with a camera model the pixel
/// size may be left out (`default_ps`: a nominal 0.001 mm, which scales only the mm).
resection::PixelGrid grid_of(const py::handle& image, double default_ps) {
  const Array a = check_real(image, "image");
  const bool two = a && a.size() == 2 && default_ps > 0;
  if (!a || !(a.size() == 3 || two))
    throw py::value_error(default_ps > 0
                              ? "image must be (width, height) [px] or (width, height, "
                                "pixel_size) [px, px, mm]"
                              : "image must be (width, height, pixel_size) in px, px and mm");
  resection::PixelGrid g;
  g.width = a.data()[0], g.height = a.data()[1], g.pixel_size = two ? default_ps : a.data()[2];
  if (!(g.width > 0 && g.height > 0 && g.pixel_size > 0 && std::isfinite(g.width) &&
        std::isfinite(g.height) && std::isfinite(g.pixel_size)))
    throw py::value_error("image must be (width, height, pixel_size), finite and > 0");
  return g;
}

/// The arguments that describe a problem: of Problem(), and of solve(), snooping() and
/// robust() without a Problem (resection/__init__.pyi).
struct ProblemArgs {
  py::object image_xy, ground_xyz, f, pp, sigma, approx, image, ids, camera;
};

/// The camera model of `camera=(MODEL, params)` (camera_models.hpp), or ValueError.
resection::CameraModel camera_of(const py::handle& camera) {
  if (!py::isinstance<py::tuple>(camera) && !py::isinstance<py::list>(camera))
    throw py::value_error(
        "camera must be (MODEL, params), e.g. ('OPENCV', [fx, fy, cx, cy, k1, "
        "k2, p1, p2]) [px]");
  const auto seq = camera.cast<py::sequence>();
  if (seq.size() != 2) throw py::value_error("camera must be (MODEL, params)");
  const Array params = check_real(seq[1], "camera params");
  if (!params || params.ndim() != 1) throw py::value_error("camera params must be numbers");
  resection::CameraModel m;
  const std::string e = resection::make_camera_model(
      seq[0].cast<std::string>(), std::vector<double>(params.data(), params.data() + params.size()),
      m);
  if (!e.empty()) throw py::value_error(e);
  return m;
}

/// The interior orientation and the photo coordinates [mm]: f and pp, or a camera model, and
/// pixels converted (`image`). Returns the factor of σ from the input's unit to mm.
double set_camera(PyProblem& p, const ProblemArgs& a) {
  auto& io = p.problem.interior;
  std::optional<resection::CameraModel> camera;
  if (!a.camera.is_none()) {
    if (!a.f.is_none()) throw py::value_error("give f or a camera model, not both");
    if (a.image.is_none())
      throw py::value_error("a camera model needs image=(width, height) of its pixels");
    camera = camera_of(a.camera);
  } else if (a.f.is_none()) {
    throw py::type_error("f, the principal distance [mm], is required (or a camera model)");
  }
  if (!a.image.is_none()) {
    p.pixels = grid_of(a.image, camera ? 0.001 : 0.0);
    p.image = pixels_to_mm(p.image, *p.pixels, camera ? &*camera : nullptr);
  }
  if (camera) {
    io = camera->interior(*p.pixels);
    p.camera = camera;
    return p.pixels->pixel_size;
  }
  io.f = number(a.f, "f");
  if (!(io.f > 0) || !std::isfinite(io.f))
    throw py::value_error("f must be a finite number > 0 [mm]");
  if (!a.pp.is_none()) {
    const Array pp = check_real(a.pp, "pp");
    if (!pp || pp.size() != 2) throw py::value_error("pp must be (x0, y0) [mm]");
    io.x0 = pp.data()[0], io.y0 = pp.data()[1];
  }
  return p.pixels ? p.pixels->pixel_size : 1.0;
}

/// The points' names: a sequence of distinct str (not one str), or ValueError/TypeError.
std::vector<std::string> ids_of(const py::handle& ids) {
  if (py::isinstance<py::str>(ids) || !py::isinstance<py::sequence>(ids))
    throw py::type_error("ids must be a sequence of str, one per point");
  std::vector<std::string> out;
  for (const py::handle item : ids.cast<py::sequence>()) {
    if (!py::isinstance<py::str>(item))
      throw py::type_error("ids must be str, not " + std::string(py::str(py::type::of(item))));
    out.push_back(item.cast<std::string>());
  }
  std::vector<std::string> sorted = out;
  std::sort(sorted.begin(), sorted.end());
  const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
  if (dup != sorted.end()) throw py::value_error("the point id " + *dup + " is given twice");
  return out;
}

/// resection.Problem(image_xy, ground_xyz, f=..., ...): see the stub (resection/__init__.pyi).
std::shared_ptr<PyProblem> make_problem(const ProblemArgs& a) {
  auto p = std::make_shared<PyProblem>();
  auto& pb = p->problem;
  p->image = rows_array(a.image_xy, 2, "image_xy");
  p->ground = rows_array(a.ground_xyz, 3, "ground_xyz");
  if (p->image.shape(0) != p->ground.shape(0))
    throw py::value_error("image_xy has " + std::to_string(p->image.shape(0)) +
                          " rows and ground_xyz " + std::to_string(p->ground.shape(0)) +
                          ": one row per point");
  const double scale = set_camera(*p, a);  // σ [input unit] → mm
  if (!a.sigma.is_none()) {
    const Array s = Array::ensure(a.sigma);
    if (s && s.ndim() == 2) {
      p->sigma = rows_array(a.sigma, 2, "sigma");
      const auto sv = p->sigma.unchecked<2>();
      for (py::ssize_t i = 0; i < sv.shape(0); ++i)
        if (!std::isfinite(sv(i, 0)) || !std::isfinite(sv(i, 1)))
          throw py::value_error("sigma of point #" + std::to_string(i) +
                                " is not a finite number (give every point its sigma)");
      if (scale != 1.0) p->sigma = scaled(p->sigma, scale);
      pb.arrays.sigma = view<2>(p->sigma);
    } else {
      pb.image_sigma = sigma_pair(a.sigma) * scale;
    }
    pb.sigma_given = true;
  }
  if (!a.approx.is_none()) p->approximation = approximation_of(a.approx);
  if (!a.ids.is_none()) {
    p->ids = ids_of(a.ids);
    pb.arrays.id = resection::StridedRows<std::string, 1>(p->ids);
  }
  pb.arrays.image = view<2>(p->image);
  pb.arrays.ground = view<3>(p->ground);
  return p;
}

/// A copy of the problem's photo coordinates [mm] (K = 2) or ground coordinates [m] (K = 3),
/// (n, K).
template <int K>
py::array_t<double> columns(const PyProblem& p, bool image) {
  const auto pts = resection::detail::points_of(p.problem);
  py::array_t<double> out({py::ssize_t(pts.size()), py::ssize_t(K)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int k = 0; k < K; ++k) o(py::ssize_t(i), k) = image ? pts.image(i, k) : pts.ground(i, k);
  return out;
}

/// The options of solve(): the library's defaults with the keyword arguments applied.
struct SolveSettings {
  resection::Options<double> options;
  resection::QualityOptions<double> quality;
};

SolveSettings settings_of(const py::kwargs& kw, bool allow_upward_view, const char* function) {
  SolveSettings s;
  s.options.allow_upward_view = allow_upward_view;
  auto positive = [](double v, const std::string& key, double upper) {
    if (!(v > 0 && v < upper) || !std::isfinite(v))
      throw py::value_error(key + " must be a finite number in (0, " + (upper < 2 ? "1)" : "inf)"));
    return v;
  };
  for (const auto& item : kw) {
    const std::string key = py::str(item.first);
    const py::handle v = item.second;
    const char* k = key.c_str();
    if (key == "max_iterations") {
      s.options.gauss_newton.max_iterations = integer(v, k);
      if (s.options.gauss_newton.max_iterations < 0)
        throw py::value_error("max_iterations must be >= 0");
    } else if (key == "position_tolerance") {
      s.options.position_tolerance = positive(number(v, k), key, HUGE_VAL);
    } else if (key == "angle_tolerance") {
      s.options.angle_tolerance = resection::deg_to_rad(positive(number(v, k), key, HUGE_VAL));
    } else if (key == "allow_upward_view") {
      s.options.allow_upward_view = boolean(v, k);
    } else if (key == "store_residuals") {
      s.options.store_residuals = boolean(v, k);
    } else if (key == "alpha0") {  // below 1e-12 the normal quantile is not computed
      s.quality.alpha0 = positive(number(v, k), key, 1.0);
      if (s.quality.alpha0 < 1e-12) throw py::value_error("alpha0 must be at least 1e-12");
    } else if (key == "beta") {
      s.quality.beta = positive(number(v, k), key, 1.0);
    } else if (key == "tau_test") {
      s.quality.tau_test = boolean(v, k);
    } else {
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + key +
                           "'");
    }
  }
  return s;
}

/// The exterior orientation at the Python edge: X0 Y0 Z0 [m], ω φ κ [degrees].
struct Eop {
  double X0 = NAN, Y0 = NAN, Z0 = NAN, omega = NAN, phi = NAN, kappa = NAN;
  static Eop of(const EO& e) {
    return {e.position.x(),
            e.position.y(),
            e.position.z(),
            resection::rad_to_deg(e.omega),
            resection::rad_to_deg(e.phi),
            resection::rad_to_deg(e.kappa)};
  }
  std::array<double, 6> values() const { return {X0, Y0, Z0, omega, phi, kappa}; }
};

/// A 6×6 covariance in m and rad as m and degrees: Σ' = D·Σ·D, D = diag(1, 1, 1, k, k, k).
py::array_t<double> in_degrees(const resection::Matrix6<double>& C) {
  py::array_t<double> out({6, 6});
  auto o = out.mutable_unchecked<2>();
  const double k = resection::rad_to_deg(1.0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) o(i, j) = C(i, j) * (i >= 3 ? k : 1.0) * (j >= 3 ? k : 1.0);
  return out;
}

/// Std devs of X0 … κ in m and rad as m and degrees.
py::array_t<double> std_in_degrees(const resection::Vector6<double>& s) {
  py::array_t<double> out(6);
  auto o = out.mutable_unchecked<1>();
  for (int j = 0; j < 6; ++j) o(j) = s(j) * (j >= 3 ? resection::rad_to_deg(1.0) : 1.0);
  return out;
}

/// The result of solve(): the library's Report, and its quality control on first use.
struct PyResult {
  resection::Report<double> report;
  std::shared_ptr<PyProblem> problem;
  resection::QualityOptions<double> qoptions;
  mutable std::shared_ptr<resection::Quality<double>> quality;
};

/// resection.solve(): the problem's adjustment, the GIL released while it runs.
PyResult solve_problem(const std::shared_ptr<PyProblem>& p, const py::kwargs& kw) {
  const SolveSettings s = settings_of(kw, p->allow_upward_view, "solve");
  PyResult r;
  r.problem = p;
  r.qoptions = s.quality;
  {
    py::gil_scoped_release release;
    r.report = p->approximation ? resection::solve(p->problem, *p->approximation, s.options)
                                : resection::solve(p->problem, s.options);
  }
  if (r.report.status == resection::Status::invalid_input) throw py::value_error(r.report.message);
  return r;
}

/// (n, 2) numpy array of 2-vectors (residuals), optionally scaled per column.
py::array_t<double> pairs(const std::vector<Eigen::Vector2d>& v, double sx = 1, double sy = 1) {
  py::array_t<double> out({py::ssize_t(v.size()), py::ssize_t(2)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    o(py::ssize_t(i), 0) = v[i](0) * sx, o(py::ssize_t(i), 1) = v[i](1) * sy;
  return out;
}

const resection::Quality<double>& quality_of(const PyResult& r) {
  if (!r.quality) {
    auto q = std::make_shared<resection::Quality<double>>();
    {
      py::gil_scoped_release release;
      *q = resection::assess(r.problem->problem, r.report, r.qoptions);
    }
    r.quality = q;
  }
  return *r.quality;
}

/// One column k (or both) of a per-point Vector2 field of the quality records.
template <class Get>
py::array_t<double> per_point(const resection::Quality<double>& q, Get get) {
  py::array_t<double> out({py::ssize_t(q.points.size()), py::ssize_t(2)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < q.points.size(); ++i) {
    const Eigen::Vector2d v = get(q.points[i]);
    o(py::ssize_t(i), 0) = v(0), o(py::ssize_t(i), 1) = v(1);
  }
  return out;
}

/// The problem of solve(), snooping() and robust(): a Problem given as the first argument, or
/// one made of the arrays and keywords.
std::shared_ptr<PyProblem> problem_from_args(const ProblemArgs& a) {
  if (py::isinstance<PyProblem>(a.image_xy)) {
    for (const py::object* o :
         {&a.ground_xyz, &a.f, &a.pp, &a.sigma, &a.approx, &a.image, &a.ids, &a.camera})
      if (!o->is_none())
        throw py::type_error(
            "a Problem holds its own data: give no ground_xyz, f, pp, sigma, approx, image, ids "
            "or camera with it");
    return a.image_xy.cast<std::shared_ptr<PyProblem>>();
  }
  return make_problem(a);
}

/// The result of snooping() or robust(): the library's Screening, its final adjustment as a
/// Result of the points it kept.
struct PyScreening {
  resection::Screening<double> screening;
  PyResult result;
};

/// Data snooping, or robust estimation with `function` ("huber", "danish"), the GIL released.
PyScreening screen(const std::shared_ptr<PyProblem>& p, const char* function,
                   const py::kwargs& kw) {
  const SolveSettings s =
      settings_of(kw, p->allow_upward_view, function == nullptr ? "snooping" : "robust");
  resection::RobustOptions<double> ro;
  if (function != nullptr) {
    if (std::string(function) == "huber")
      ro.function = resection::RobustFunction::huber;
    else if (std::string(function) != "danish")
      throw py::value_error("function must be 'huber' or 'danish'");
  }
  PyScreening out;
  {
    py::gil_scoped_release release;
    const auto& pb = p->problem;
    const auto* a = p->approximation ? &*p->approximation : nullptr;
    if (function == nullptr)
      out.screening = a ? resection::data_snooping(pb, *a, s.options, s.quality)
                        : resection::data_snooping(pb, s.options, s.quality);
    else
      out.screening = a ? resection::robust_adjustment(pb, *a, s.options, s.quality, ro)
                        : resection::robust_adjustment(pb, s.options, s.quality, ro);
  }
  if (out.screening.report.status == resection::Status::invalid_input)
    throw py::value_error(out.screening.report.message);
  auto kept = std::make_shared<PyProblem>(*p);
  kept->problem = out.screening.problem;  // records of the kept points
  out.result.report = out.screening.report;
  out.result.problem = kept;
  out.result.qoptions = s.quality;
  out.result.quality = std::make_shared<resection::Quality<double>>(out.screening.quality);
  return out;
}

/// The results of solve_batch() as numpy arrays, one row per problem, written by the library's
/// threads straight from each Solution (on the stack): about 160 bytes per problem to touch,
/// where a vector of Solutions would first touch 1.1 kB each.
struct PyBatch {
  py::array_t<double> eop, std, std_apriori, sigma0_squared;
  py::array_t<int> iterations, redundancy;
  py::array_t<std::int8_t> status;  // Status codes

  /// The arrays of m problems, not yet written (the GIL held).
  static PyBatch of_size(py::ssize_t m) {
    return {py::array_t<double>({m, py::ssize_t(6)}),
            py::array_t<double>({m, py::ssize_t(6)}),
            py::array_t<double>({m, py::ssize_t(6)}),
            py::array_t<double>(m),
            py::array_t<int>(m),
            py::array_t<int>(m),
            py::array_t<std::int8_t>(m)};
  }
};

/// Where the threads write the batch's rows: the arrays' data, taken with the GIL held.
struct BatchRows {
  double *eop, *sd, *sda, *s2;
  int *it, *red;
  std::int8_t* st;
  explicit BatchRows(PyBatch& b)
      : eop(b.eop.mutable_data()),
        sd(b.std.mutable_data()),
        sda(b.std_apriori.mutable_data()),
        s2(b.sigma0_squared.mutable_data()),
        it(b.iterations.mutable_data()),
        red(b.redundancy.mutable_data()),
        st(b.status.mutable_data()) {}

  /// Row k from its Solution (angles and their σ in degrees).
  void store(const resection::Solution<double>& s, std::size_t k) const {
    const auto v = Eop::of(s.estimate).values();
    const double deg = resection::rad_to_deg(1.0);
    for (std::size_t j = 0; j < 6; ++j) {
      eop[6 * k + j] = v[j];
      sd[6 * k + j] = s.precision.std_dev(Eigen::Index(j)) * (j >= 3 ? deg : 1.0);
      sda[6 * k + j] = s.precision.std_dev_apriori(Eigen::Index(j)) * (j >= 3 ? deg : 1.0);
    }
    s2[k] = s.precision.sigma0_squared;
    it[k] = s.iterations;
    red[k] = s.precision.redundancy;
    st[k] = std::int8_t(s.status);
  }
};

/// resection.solve_batch(): solve_compact() from each problem's approximation (solve() without
/// one) on the library's thread pool, the GIL released.
PyBatch solve_batch(const std::vector<std::shared_ptr<PyProblem>>& problems, int threads,
                    const py::kwargs& kw) {
  const SolveSettings s = settings_of(kw, false, "solve_batch");
  if (threads < 0 || threads > 4096) throw py::value_error("threads must be 0 (all cores) to 4096");
  for (std::size_t k = 0; k < problems.size(); ++k)
    if (!problems[k])
      throw py::type_error("problems[" + std::to_string(k) + "] is None, not a Problem");
  const auto n = py::ssize_t(problems.size());
  PyBatch b = PyBatch::of_size(n);
  const BatchRows rows(b);
  resection::Options<double> upward = s.options;
  upward.allow_upward_view = true;
  py::gil_scoped_release release;
  resection::parallel_for(problems.size(), threads, [&](std::size_t k) {
    const PyProblem& p = *problems[k];
    const auto& o = p.allow_upward_view ? upward : s.options;
    rows.store(p.approximation ? resection::solve_compact(p.problem, *p.approximation, o)
                               : resection::Solution<double>(resection::solve(p.problem, o)),
               k);
  });
  return b;
}

/// The offsets of the problems of a stacked batch: counts (m,) of non-negative ints summing to
/// the rows n of its point arrays; offsets[k] is the first row of problem k.
std::vector<std::size_t> batch_offsets(const py::handle& counts, py::ssize_t n) {
  const py::array c = py::array::ensure(counts);
  if (!c || c.ndim() != 1 || (c.dtype().kind() != 'i' && c.dtype().kind() != 'u'))
    throw py::value_error("counts must be a 1-d array of ints: the points of each problem");
  const auto ints = py::array_t<long long, py::array::forcecast>::ensure(c);
  std::vector<std::size_t> offsets(std::size_t(ints.size()) + 1, 0);
  for (py::ssize_t k = 0; k < ints.size(); ++k) {
    const long long m = ints.data()[k];
    if (m < 0) throw py::value_error("counts[" + std::to_string(k) + "] is negative");
    offsets[std::size_t(k) + 1] = offsets[std::size_t(k)] + std::size_t(m);
  }
  if (offsets.back() != std::size_t(n))
    throw py::value_error("counts sum to " + std::to_string(offsets.back()) +
                          ", the point arrays have " + std::to_string(n) + " rows");
  return offsets;
}

/// resection.solve_batch(image_xy, ground_xyz, counts=..., f=..., ...): m problems of one camera
/// given as stacked numpy arrays, problem k the counts[k] rows after those of the problems
/// before it, each solved from approx[k] (a row of NaN or no approx: the closed-form start).
/// Each problem's views are made on its thread: no Python object per problem.
PyBatch solve_batch_arrays(const py::object& image_xy, const py::object& ground_xyz,
                           const py::object& counts, const py::object& f, const py::object& pp,
                           const py::object& sigma, const py::object& approx, int threads,
                           const py::kwargs& kw) {
  const SolveSettings s = settings_of(kw, false, "solve_batch");
  if (threads < 0 || threads > 4096) throw py::value_error("threads must be 0 (all cores) to 4096");
  if (!sigma.is_none() && py::array::ensure(sigma) && py::array::ensure(sigma).ndim() == 2)
    throw py::value_error("solve_batch() takes one sigma (sx, sy) for all problems");
  // the problem of every batch member but its points: camera and weights (checked here)
  const auto base = make_problem(
      {image_xy, ground_xyz, f, pp, sigma, py::none(), py::none(), py::none(), py::none()});
  const std::vector<std::size_t> offsets = batch_offsets(counts, base->image.shape(0));
  const auto m = py::ssize_t(offsets.size() - 1);
  Array starts;
  if (!approx.is_none()) {
    starts = rows_array(approx, 6, "approx");
    if (starts.shape(0) != m)
      throw py::value_error("approx has " + std::to_string(starts.shape(0)) + " rows for " +
                            std::to_string(m) + " problems");
  }
  PyBatch b = PyBatch::of_size(m);
  const BatchRows rows(b);
  const Array& image = base->image;  // in mm
  const Array& ground = base->ground;
  const bool have_starts = !approx.is_none();
  const auto start = [&](std::size_t k) {
    const auto* row =
        reinterpret_cast<const char*>(starts.data()) + starts.strides(0) * py::ssize_t(k);
    double v[6];
    for (int j = 0; j < 6; ++j)
      v[j] = *reinterpret_cast<const double*>(row + starts.strides(1) * j);
    return EO::from_degrees(v[0], v[1], v[2], v[3], v[4], v[5]);
  };
  py::gil_scoped_release release;
  resection::parallel_for(std::size_t(m), threads, [&](std::size_t k) {
    resection::Problem<double> p = base->problem;
    const std::size_t first = offsets[k], count = offsets[k + 1] - first;
    const auto at = [first](const Array& a) {
      return reinterpret_cast<const double*>(reinterpret_cast<const char*>(a.data()) +
                                             a.strides(0) * py::ssize_t(first));
    };
    p.arrays.image = resection::StridedRows<double, 2>(count > 0 ? at(image) : nullptr, count,
                                                       image.strides(0), image.strides(1));
    p.arrays.ground = resection::StridedRows<double, 3>(count > 0 ? at(ground) : nullptr, count,
                                                        ground.strides(0), ground.strides(1));
    const EO a =
        have_starts ? start(k) : EO::from_vector(resection::Vector6<double>::Constant(NAN));
    rows.store(a.to_vector().allFinite()
                   ? resection::solve_compact(p, a, s.options)
                   : resection::Solution<double>(resection::solve(p, s.options)),
               k);
  });
  return b;
}

/// The problems of the images of a file or a COLMAP model (records, in mm); InputError at the
/// first error.
std::vector<std::shared_ptr<PyProblem>> problems_of(resection::ImagesResult& r,
                                                    const std::string& file) {
  if (!r.ok()) raise_input_error(r.error);
  std::vector<std::shared_ptr<PyProblem>> out;
  for (auto& block : r.images) {
    if (!block.read.ok()) raise_input_error(block.read.error);
    auto& d = block.read.data;
    // what resect does before the adjustment and this module does not (yet): refused, not
    // silently left undone
    const int line = d.crs.line != 0 ? d.crs.line : d.refraction_line;
    if (line != 0)
      raise_input_error({resection::ReadError::Kind::parse, file, line,
                         d.crs.line != 0
                             ? "`crs`: the module does not convert coordinate reference systems "
                               "yet (resect does; in C++, resection/geodesy.hpp)"
                             : "`refraction`: the module does not correct for refraction yet "
                               "(resect does)"});
    auto p = std::make_shared<PyProblem>();
    p->problem = std::move(d.problem);
    p->approximation = d.approximation;
    p->pixels = d.pixels;
    p->camera = d.camera;
    p->allow_upward_view = d.allow_upward_view;
    p->name = block.name;
    out.push_back(std::move(p));
  }
  return out;
}

/// resection.read(path): the problems of an observation file.
/// A path argument: str or os.PathLike (os.fspath()).
std::string path_of(const py::object& path) {
  const py::object p = py::module_::import("os").attr("fspath")(path);
  if (!py::isinstance<py::str>(p))
    throw py::type_error("the path must be a str or os.PathLike of str");
  return p.cast<std::string>();
}

std::vector<std::shared_ptr<PyProblem>> read_file(const py::object& file) {
  const std::string path = path_of(file);
  resection::ImagesResult r;
  {
    py::gil_scoped_release release;
    r = resection::read_image_file(path);
  }
  return problems_of(r, path);
}

/// resection.read_colmap(dir, sigma_px): every image of a COLMAP model (text or binary), its
/// stored pose the approximation (colmap.hpp: colmap_images()).
std::vector<std::shared_ptr<PyProblem>> read_colmap(const py::object& path, double sigma_px) {
  const std::string dir = path_of(path);
  if (!(sigma_px > 0) || !std::isfinite(sigma_px))
    throw py::value_error("sigma_px must be a finite number > 0 [px]");
  resection::ImagesResult r;
  {
    py::gil_scoped_release release;
    const resection::ColmapRead model = resection::read_colmap(dir);
    if (!model.ok()) {
      r.error = model.error;
    } else {
      resection::ColmapProblemOptions o;
      o.sigma_px = sigma_px;
      r = resection::colmap_images(model.model, o);
    }
  }
  return problems_of(r, dir);
}

/// resection.simulate(problem, truth, runs, seed, threads): the predicted precision at the true
/// pose beside that of `runs` noisy realisations, as a dict (m and degrees).
py::dict simulate(const std::shared_ptr<PyProblem>& p, const py::object& truth, int runs,
                  std::uint64_t seed, int threads, const py::kwargs& kw) {
  const SolveSettings s = settings_of(kw, p->allow_upward_view, "simulate");
  if (runs < 2 || threads < 0) throw py::value_error("simulate() needs runs >= 2 and threads >= 0");
  if (truth.is_none() && !p->approximation)
    throw py::value_error("simulate() needs the true pose: truth=(X0, Y0, Z0, omega, phi, kappa)");
  const EO t = truth.is_none() ? *p->approximation : approximation_of(truth);
  resection::SimulationOptions<double> so;
  so.runs = runs, so.seed = seed, so.threads = threads;
  resection::SimulationReport<double> r;
  {
    py::gil_scoped_release release;
    r = resection::simulate(p->problem, t, so, s.options);
  }
  if (r.status == resection::Status::invalid_input) throw py::value_error(r.message);
  auto in_units = [&](const Eigen::VectorXd& v) {
    py::array_t<double> out(py::ssize_t(v.size()));
    for (Eigen::Index a = 0; a < v.size(); ++a)
      out.mutable_data()[a] =
          v(a) * (r.parameter_index[std::size_t(a)] >= 3 && r.parameter_index[std::size_t(a)] < 6
                      ? resection::rad_to_deg(1.0)
                      : 1.0);
    return out;
  };
  auto matrix = [](const Eigen::MatrixXd& m) {
    py::array_t<double> out({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      for (Eigen::Index j = 0; j < m.cols(); ++j) out.mutable_at(i, j) = m(i, j);
    return out;
  };
  py::dict d;
  d["status"] = resection::to_string(r.status);
  d["message"] = r.message;
  py::list names;
  for (const int k : r.parameter_index) names.append(resection::theta_name(k, r.interior));
  d["parameters"] = names;
  d["runs"] = r.runs, d["usable_runs"] = r.usable_runs, d["redundancy"] = r.redundancy;
  if (!r.ok()) return d;
  d["predicted_std"] = in_units(r.predicted_std_dev);
  d["empirical_std"] = in_units(r.empirical_std_dev);
  d["mean_error"] = in_units(r.mean_error);
  d["predicted_correlation"] = matrix(r.predicted_correlation);
  d["empirical_correlation"] = matrix(r.empirical_correlation);
  d["mean_sigma0_squared"] = r.mean_sigma0_squared;
  d["rejection_rate"] = r.rejection_rate;
  d["alpha"] = r.alpha;
  return d;
}

void bind_problem(py::module_& m);
void bind_quality(py::module_& m);
void bind_result(py::module_& m);
void bind_screening(py::module_& m);
void bind_batch(py::module_& m);

}  // namespace

// The keywords of ProblemArgs, in its order (a macro: pybind11 takes them as arguments of def()).
#define PROBLEM_ARGS                                                                             \
  py::arg("image_xy"),                                                                           \
      py::arg("ground_xyz") = py::none(), py::kw_only(), py::arg("f") = py::none(),              \
      py::arg("pp") = py::none(), py::arg("sigma") = py::none(), py::arg("approx") = py::none(), \
      py::arg("image") = py::none(), py::arg("ids") = py::none(), py::arg("camera") = py::none()

PYBIND11_MODULE(_resection, m) {
  m.doc() =
      "Photogrammetric space resection (the C++ library resection): see resection/__init__.pyi";
  m.attr("__version__") = RESECTION_VERSION_STRING;
  input_error = PyErr_NewExceptionWithDoc(
      "resection.InputError",
      "An observation file with an error: .file, .line (0: none) and .message.", PyExc_ValueError,
      nullptr);
  m.attr("InputError") = py::handle(input_error);

  bind_problem(m);
  bind_quality(m);
  bind_result(m);
  bind_screening(m);
  bind_batch(m);

  // solve(), snooping() and robust() take a Problem, or the arguments of one (ProblemArgs).
  using O = const py::object&;
  m.def(
      "solve",
      [](O xy, O xyz, O f, O pp, O sigma, O approx, O image, O ids, O camera,
         const py::kwargs& kw) {
        return solve_problem(problem_from_args({xy, xyz, f, pp, sigma, approx, image, ids, camera}),
                             kw);
      },
      "solve(problem, **options) or solve(image_xy, ground_xyz, *, f=None, pp=None, sigma=None, "
      "approx=None, image=None, ids=None, camera=None, **options) -> Result: the space "
      "resection of one image (mm, m, degrees; see the stub __init__.pyi and docs/python.md).",
      PROBLEM_ARGS);
  m.def(
      "snooping",
      [](O xy, O xyz, O f, O pp, O sigma, O approx, O image, O ids, O camera,
         const py::kwargs& kw) {
        return screen(problem_from_args({xy, xyz, f, pp, sigma, approx, image, ids, camera}),
                      nullptr, kw);
      },
      "snooping(problem or the arguments of solve(), **options) -> Screening: Baarda's data "
      "snooping, one point removed at a time.",
      PROBLEM_ARGS);
  m.def(
      "robust",
      [](O xy, O xyz, O f, O pp, O sigma, O approx, O image, O ids, O camera,
         const std::string& function, const py::kwargs& kw) {
        return screen(problem_from_args({xy, xyz, f, pp, sigma, approx, image, ids, camera}),
                      function.c_str(), kw);
      },
      "robust(problem or the arguments of solve(), function='danish', **options) -> Screening: "
      "robust estimation (IRLS), the rejected points tested again.",
      PROBLEM_ARGS, py::arg("function") = "danish");
  m.def("read", &read_file,
        "read(path) -> list[Problem]: the images of an observation file; InputError on an error.",
        py::arg("path"));
  m.def("read_colmap", &read_colmap,
        "read_colmap(path, *, sigma_px=1.0) -> list[Problem]: every image of a COLMAP model.",
        py::arg("path"), py::kw_only(), py::arg("sigma_px") = 1.0);
  m.def("simulate", &simulate,
        "simulate(problem, *, truth=None, runs=1000, seed=1, threads=0, **options) -> dict: "
        "the predicted precision beside that of noisy realisations.",
        py::arg("problem"), py::kw_only(), py::arg("truth") = py::none(), py::arg("runs") = 1000,
        py::arg("seed") = 1, py::arg("threads") = 0);
  m.def("solve_batch", &solve_batch_arrays,
        "solve_batch(image_xy, ground_xyz, *, counts, f, pp=None, sigma=None, approx=None, "
        "threads=0, **options) -> Batch: problems of one camera stacked in numpy arrays, "
        "problem k the counts[k] rows after the problems before it.",
        py::arg("image_xy"), py::arg("ground_xyz"), py::kw_only(), py::arg("counts"), py::arg("f"),
        py::arg("pp") = py::none(), py::arg("sigma") = py::none(), py::arg("approx") = py::none(),
        py::arg("threads") = 0);
  m.def("solve_batch", &solve_batch,
        "solve_batch(problems, *, threads=0, **options) -> Batch: every problem on the "
        "library's thread pool, the GIL released.",
        py::arg("problems"), py::kw_only(), py::arg("threads") = 0);
}

namespace {

// The bind_* functions are the classes' tables of properties (one line each, however many).

void bind_problem(py::module_& m) {
  py::class_<Eop>(m, "EOP", "The exterior orientation: X0 Y0 Z0 [m], omega phi kappa [degrees].")
      .def_readonly("X0", &Eop::X0)
      .def_readonly("Y0", &Eop::Y0)
      .def_readonly("Z0", &Eop::Z0)
      .def_readonly("omega", &Eop::omega)
      .def_readonly("phi", &Eop::phi)
      .def_readonly("kappa", &Eop::kappa)
      .def("as_array", [](const Eop& e) { return py::array_t<double>(6, e.values().data()); })
      .def("__len__", [](const Eop&) { return 6; })
      .def("__getitem__",
           [](const Eop& e, int i) {
             if (i < 0) i += 6;
             if (i < 0 || i >= 6) throw py::index_error("EOP has 6 values");
             return e.values()[std::size_t(i)];
           })
      .def("__repr__", [](const Eop& e) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "EOP(X0=%.4f, Y0=%.4f, Z0=%.4f, omega=%.7f, phi=%.7f, kappa=%.7f)", e.X0,
                      e.Y0, e.Z0, e.omega, e.phi, e.kappa);
        return std::string(buf);
      });

  py::class_<PyProblem, std::shared_ptr<PyProblem>>(m, "Problem")
      .def(py::init([](const py::object& xy, const py::object& xyz, const py::object& f,
                       const py::object& pp, const py::object& sigma, const py::object& approx,
                       const py::object& image, const py::object& ids, const py::object& camera) {
             if (xyz.is_none()) throw py::type_error("Problem() needs ground_xyz");
             return make_problem({xy, xyz, f, pp, sigma, approx, image, ids, camera});
           }),
           PROBLEM_ARGS)
      .def_readonly("name", &PyProblem::name)
      .def_property_readonly(
          "num_points", [](const PyProblem& p) { return resection::detail::num_points(p.problem); })
      .def_property_readonly("f", [](const PyProblem& p) { return p.problem.interior.f; })
      .def_property_readonly("image_xy", [](const PyProblem& p) { return columns<2>(p, true); })
      .def_property_readonly("ground_xyz", [](const PyProblem& p) { return columns<3>(p, false); })
      .def_property_readonly("ids",
                             [](const PyProblem& p) {
                               const auto pts = resection::detail::points_of(p.problem);
                               std::vector<std::string> out;
                               for (std::size_t i = 0; i < pts.size(); ++i)
                                 out.push_back(pts.point_id(i));
                               return out;
                             })
      .def_property_readonly("approx", [](const PyProblem& p) -> py::object {
        if (!p.approximation) return py::none();
        return py::cast(Eop::of(*p.approximation));
      });
}

void bind_quality(py::module_& m) {
  py::class_<resection::Quality<double>, std::shared_ptr<resection::Quality<double>>>(m, "Quality")
      .def_property_readonly("computed",
                             [](const resection::Quality<double>& q) { return q.computed; })
      .def_property_readonly("message",
                             [](const resection::Quality<double>& q) { return q.message; })
      .def_property_readonly("global_test",
                             [](const resection::Quality<double>& q) {
                               py::dict d;
                               d["defined"] = q.global.defined;
                               d["relative"] = q.global.relative;
                               d["statistic"] = q.global.statistic;
                               d["dof"] = q.global.dof;
                               d["lower"] = q.global.lower;
                               d["upper"] = q.global.upper;
                               d["alpha"] = q.global.alpha;
                               d["passed"] = q.global.passed;
                               return d;
                             })
      .def_property_readonly("redundancy",
                             [](const resection::Quality<double>& q) {
                               return per_point(q, [](const auto& p) { return p.redundancy; });
                             })
      .def_property_readonly("w",
                             [](const resection::Quality<double>& q) {
                               return per_point(q, [](const auto& p) { return p.w; });
                             })
      .def_property_readonly("tau",
                             [](const resection::Quality<double>& q) {
                               return per_point(q, [](const auto& p) { return p.tau; });
                             })
      .def_property_readonly("mdb",
                             [](const resection::Quality<double>& q) {
                               return per_point(q, [](const auto& p) { return p.mdb; });
                             })
      .def_property_readonly("flagged",
                             [](const resection::Quality<double>& q) {
                               py::array_t<bool> out(py::ssize_t(q.points.size()));
                               auto o = out.mutable_unchecked<1>();
                               for (std::size_t i = 0; i < q.points.size(); ++i)
                                 o(py::ssize_t(i)) = q.points[i].flagged;
                               return out;
                             })
      .def_property_readonly("tau_test",
                             [](const resection::Quality<double>& q) { return q.tau_test; })
      .def_property_readonly("critical",
                             [](const resection::Quality<double>& q) { return q.critical; })
      .def_property_readonly("worst_point",
                             [](const resection::Quality<double>& q) { return q.worst_point; });
}

void bind_result(py::module_& m) {
  py::class_<PyResult>(m, "Result")
      .def_property_readonly(
          "status", [](const PyResult& r) { return resection::to_string(r.report.status); })
      .def_property_readonly("usable", [](const PyResult& r) { return r.report.usable(); })
      .def_property_readonly("message", [](const PyResult& r) { return r.report.message; })
      .def_property_readonly("notes", [](const PyResult& r) { return r.report.notes; })
      .def_property_readonly("eop", [](const PyResult& r) { return Eop::of(r.report.estimate); })
      .def_property_readonly("approximation",
                             [](const PyResult& r) { return Eop::of(r.report.approximation); })
      .def_property_readonly(
          "approximation_source",
          [](const PyResult& r) { return resection::to_string(r.report.approximation_source); })
      .def_property_readonly(
          "covariance", [](const PyResult& r) { return in_degrees(r.report.precision.covariance); })
      .def_property_readonly(
          "covariance_apriori",
          [](const PyResult& r) { return in_degrees(r.report.precision.covariance_apriori); })
      .def_property_readonly(
          "std", [](const PyResult& r) { return std_in_degrees(r.report.precision.std_dev); })
      .def_property_readonly(
          "std_apriori",
          [](const PyResult& r) { return std_in_degrees(r.report.precision.std_dev_apriori); })
      .def_property_readonly("correlation",
                             [](const PyResult& r) {
                               py::array_t<double> out({6, 6});
                               auto o = out.mutable_unchecked<2>();
                               for (int i = 0; i < 6; ++i)
                                 for (int j = 0; j < 6; ++j)
                                   o(i, j) = r.report.precision.correlation(i, j);
                               return out;
                             })
      .def_property_readonly("sigma0_squared",
                             [](const PyResult& r) { return r.report.precision.sigma0_squared; })
      .def_property_readonly("vtpv", [](const PyResult& r) { return r.report.precision.vtpv; })
      .def_property_readonly("redundancy",
                             [](const PyResult& r) { return r.report.precision.redundancy; })
      .def_property_readonly("relative_precision",
                             [](const PyResult& r) { return r.report.relative_precision; })
      .def_property_readonly("iterations", [](const PyResult& r) { return r.report.iterations; })
      .def_property_readonly("residuals",
                             [](const PyResult& r) { return pairs(r.report.residuals); })
      .def_property_readonly("residuals_px",
                             [](const PyResult& r) -> py::object {
                               if (!r.problem->pixels) return py::none();
                               const double ps = r.problem->pixels->pixel_size;
                               return pairs(r.report.residuals, 1 / ps, -1 / ps);
                             })
      .def_property_readonly("rotation_matrix",
                             [](const PyResult& r) {
                               const auto M = resection::rotation_matrix(r.report.estimate.omega,
                                                                         r.report.estimate.phi,
                                                                         r.report.estimate.kappa);
                               py::array_t<double> out({3, 3});
                               auto o = out.mutable_unchecked<2>();
                               for (int i = 0; i < 3; ++i)
                                 for (int j = 0; j < 3; ++j) o(i, j) = M(i, j);
                               return out;
                             })
      .def_property_readonly("quaternion",
                             [](const PyResult& r) {
                               const auto q = resection::quaternion_of(r.report.estimate);
                               const double v[4] = {q.w(), q.x(), q.y(), q.z()};
                               return py::array_t<double>(4, v);
                             })
      .def("to_opencv",
           [](const PyResult& r) {
             const auto cv = resection::to_opencv(r.report.estimate);
             const double rv[3] = {cv.rvec(0), cv.rvec(1), cv.rvec(2)};
             const double tv[3] = {cv.tvec(0), cv.tvec(1), cv.tvec(2)};
             return py::make_tuple(py::array_t<double>(3, rv), py::array_t<double>(3, tv));
           })
      .def_property_readonly("quality",
                             [](const PyResult& r) {
                               quality_of(r);
                               return r.quality;
                             })
      .def("__repr__", [](const PyResult& r) {
        return "<resection.Result " + std::string(resection::to_string(r.report.status)) + ">";
      });
}

void bind_screening(py::module_& m) {
  py::class_<PyScreening>(m, "Screening")
      .def_readonly("result", &PyScreening::result)
      .def_property_readonly("message", [](const PyScreening& s) { return s.screening.message; })
      .def_property_readonly("rejected",
                             [](const PyScreening& s) {
                               py::list out;
                               for (const auto& r : s.screening.rejected) {
                                 py::dict d;
                                 d["row"] = r.index;
                                 d["id"] = r.id;
                                 d["coordinate"] = r.coordinate == 0 ? "x" : "y";
                                 d["statistic"] = r.statistic;
                                 d["by_consensus"] = r.by_consensus;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("kept",
                             [](const PyScreening& s) {
                               py::array_t<py::ssize_t> out(py::ssize_t(s.screening.kept.size()));
                               auto* o = out.mutable_data();
                               for (std::size_t k = 0; k < s.screening.kept.size(); ++k)
                                 o[k] = py::ssize_t(s.screening.kept[k]);
                               return out;
                             })
      .def_property_readonly("weights",
                             [](const PyScreening& s) {
                               return py::array_t<double>(py::ssize_t(s.screening.weights.size()),
                                                          s.screening.weights.data());
                             })
      .def_property_readonly("rounds", [](const PyScreening& s) { return s.screening.rounds; })
      .def_property_readonly("refused", [](const PyScreening& s) { return s.screening.refused; })
      .def_property_readonly("settled", [](const PyScreening& s) { return s.screening.settled; })
      .def_property_readonly("from_consensus",
                             [](const PyScreening& s) { return s.screening.from_consensus; })
      .def("__repr__", [](const PyScreening& s) {
        return "<resection.Screening " + std::to_string(s.screening.rejected.size()) +
               " rejected, " + resection::to_string(s.screening.report.status) + ">";
      });
}

void bind_batch(py::module_& m) {
  py::class_<PyBatch>(m, "Batch")
      .def("__len__", [](const PyBatch& b) { return b.status.size(); })
      .def_property_readonly("status",
                             [](const PyBatch& b) {
                               py::list out;
                               const std::int8_t* st = b.status.data();
                               for (py::ssize_t k = 0; k < b.status.size(); ++k)
                                 out.append(resection::to_string(resection::Status(st[k])));
                               return out;
                             })
      .def_property_readonly("usable",
                             [](const PyBatch& b) {
                               py::array_t<bool> out(b.status.size());
                               const std::int8_t* st = b.status.data();
                               bool* o = out.mutable_data();
                               for (py::ssize_t k = 0; k < b.status.size(); ++k)
                                 o[k] = resection::Status(st[k]) == resection::Status::converged;
                               return out;
                             })
      .def_readonly("eop", &PyBatch::eop)
      .def_readonly("std", &PyBatch::std)
      .def_readonly("std_apriori", &PyBatch::std_apriori)
      .def_readonly("sigma0_squared", &PyBatch::sigma0_squared)
      .def_readonly("iterations", &PyBatch::iterations)
      .def_readonly("redundancy", &PyBatch::redundancy);
}

}  // namespace
