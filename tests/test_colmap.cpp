// COLMAP's sparse models (colmap.hpp): synthetic models written here, in text and in binary,
// by this file's own writer (the layout of COLMAP's reconstruction_io.cc), with known poses;
// read back, resected, compared with the truth, with the optimum of COLMAP's own pixel
// residuals (written out here from COLMAP's definitions), and broken in the ways a file breaks.

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <resection/colmap.hpp>
#include <resection/outliers.hpp>
#include <resection/solve.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

/// The truth of a synthetic model: a SIMPLE_RADIAL camera (f cx cy k), images around a cloud of
/// 3D points, each 2D point with Gaussian noise.
struct Truth {
  double f = 1200, cx = 960.5, cy = 540.25, k = -0.08;  // COLMAP's pixels
  int width = 1920, height = 1080;
  std::vector<Eigen::Quaterniond> q;  // cam_from_world
  std::vector<Eigen::Vector3d> t;
  std::vector<Eigen::Vector3d> X;  // 3D points, ids 1 … n
  struct Obs {
    double x, y;
    std::int64_t point;  // −1: none
  };
  std::vector<std::vector<Obs>> obs;  // per image
};

/// COLMAP's SIMPLE_RADIAL projection of X by image i (models.h: ImgFromCam and Distortion).
Eigen::Vector2d colmap_pixel(const Truth& m, const Eigen::Quaterniond& q, const Eigen::Vector3d& t,
                             const Eigen::Vector3d& X) {
  const Eigen::Vector3d c = q.toRotationMatrix() * X + t;
  const double u = c.x() / c.z(), v = c.y() / c.z();
  const double r2 = u * u + v * v, radial = m.k * r2;
  return {m.f * (u + u * radial) + m.cx, m.f * (v + v * radial) + m.cy};
}

Truth make_truth(int images, int points, double noise_px, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  Truth m;
  for (int j = 0; j < points; ++j) m.X.emplace_back(8 * U(rng), 5 * U(rng), 3 * U(rng));
  for (int i = 0; i < images; ++i) {
    // Cameras on a circle of 20 m looking at the origin, a little tilted.
    const double a = 2 * M_PI * i / images;
    const Eigen::Vector3d C(20 * std::cos(a), 20 * std::sin(a), 4 + U(rng));
    const Eigen::Vector3d z = -C.normalized();  // forward
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R.row(0) = x, R.row(1) = y, R.row(2) = z;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.02 * U(rng), Eigen::Vector3d::UnitX()) *
                               Eigen::Quaterniond(R));
    m.q.push_back(q);
    m.t.push_back(-(q.toRotationMatrix() * C));
    std::vector<Truth::Obs> o;
    for (int j = 0; j < points; ++j) {
      const Eigen::Vector2d px = colmap_pixel(m, q, m.t.back(), m.X[std::size_t(j)]);
      if (px.x() < 0 || px.x() > m.width || px.y() < 0 || px.y() > m.height) continue;
      o.push_back({px.x() + noise_px * N(rng), px.y() + noise_px * N(rng), j + 1});
    }
    o.push_back({100.0, 100.0, -1});  // a 2D point without a 3D point
    m.obs.push_back(o);
  }
  return m;
}

/// The model in COLMAP's text format, written by hand.
void write_text(const Truth& m, const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream c(dir / "cameras.txt"), im(dir / "images.txt"), p(dir / "points3D.txt");
  c.precision(17), im.precision(17), p.precision(17);
  c << "# Camera list\n1 SIMPLE_RADIAL " << m.width << " " << m.height << " " << m.f << " " << m.cx
    << " " << m.cy << " " << m.k << "\n";
  im << "# Image list with two lines of data per image:\n";
  for (std::size_t i = 0; i < m.q.size(); ++i) {
    const auto& q = m.q[i];
    im << i + 1 << " " << q.w() << " " << q.x() << " " << q.y() << " " << q.z() << " " << m.t[i].x()
       << " " << m.t[i].y() << " " << m.t[i].z() << " 1 photo " << i + 1 << ".jpg\n";
    for (std::size_t k = 0; k < m.obs[i].size(); ++k)
      im << (k ? " " : "") << m.obs[i][k].x << " " << m.obs[i][k].y << " " << m.obs[i][k].point;
    im << "\n";
  }
  p << "# 3D point list\n";
  for (std::size_t j = 0; j < m.X.size(); ++j)
    p << j + 1 << " " << m.X[j].x() << " " << m.X[j].y() << " " << m.X[j].z() << " 10 20 30 0.5\n";
}

/// Little-endian packing, written here.
struct Pack {
  std::string s;
  void raw(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) s.push_back(char((v >> (8 * k)) & 0xFF));
  }
  void d(double v) {
    std::uint64_t w;
    std::memcpy(&w, &v, 8);
    raw(w, 8);
  }
};

/// The model in COLMAP's binary format, written by hand; returns the bytes of each file.
void write_binary(const Truth& m, const fs::path& dir) {
  fs::create_directories(dir);
  Pack c, im, p;
  c.raw(1, 8), c.raw(1, 4), c.raw(2, 4), c.raw(std::uint64_t(m.width), 8);  // SIMPLE_RADIAL = 2
  c.raw(std::uint64_t(m.height), 8), c.d(m.f), c.d(m.cx), c.d(m.cy), c.d(m.k);
  im.raw(m.q.size(), 8);
  for (std::size_t i = 0; i < m.q.size(); ++i) {
    im.raw(i + 1, 4);
    for (double v :
         {m.q[i].w(), m.q[i].x(), m.q[i].y(), m.q[i].z(), m.t[i].x(), m.t[i].y(), m.t[i].z()})
      im.d(v);
    im.raw(1, 4);
    im.s += "photo " + std::to_string(i + 1) + ".jpg";
    im.s.push_back('\0');
    im.raw(m.obs[i].size(), 8);
    for (const auto& o : m.obs[i]) {
      im.d(o.x), im.d(o.y);
      im.raw(o.point < 0 ? ~std::uint64_t(0) : std::uint64_t(o.point), 8);
    }
  }
  p.raw(m.X.size(), 8);
  for (std::size_t j = 0; j < m.X.size(); ++j) {
    p.raw(j + 1, 8), p.d(m.X[j].x()), p.d(m.X[j].y()), p.d(m.X[j].z());
    p.raw(10, 1), p.raw(20, 1), p.raw(30, 1), p.d(0.5), p.raw(0, 8);
  }
  for (auto [name, pack] : {std::make_pair("cameras.bin", &c), std::make_pair("images.bin", &im),
                            std::make_pair("points3D.bin", &p)}) {
    std::ofstream out(dir / name, std::ios::binary);
    out << pack->s;
  }
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("resection_test_colmap_" + name);
  fs::remove_all(dir);
  return dir;
}

resection::Options<double> options() {
  resection::Options<double> o;
  o.allow_upward_view = true;
  return o;
}

}  // namespace

TEST_CASE("colmap: text and binary models read alike, and give the truth back", "[colmap]") {
  const Truth truth = make_truth(6, 120, 0.5, 1);
  const fs::path text = scratch("text"), binary = scratch("binary");
  write_text(truth, text);
  write_binary(truth, binary);
  const auto a = resection::read_colmap(text.string()), b = resection::read_colmap(binary.string());
  INFO(a.error.what() << " / " << b.error.what());
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK_FALSE(a.model.binary);
  CHECK(b.model.binary);
  REQUIRE(a.model.images.size() == 6);
  REQUIRE(b.model.images.size() == 6);
  CHECK(a.model.images[2].name == "photo 3.jpg");  // a name with a space
  CHECK(b.model.images[2].name == "photo 3.jpg");
  CHECK(a.model.images[0].points2D.size() == truth.obs[0].size());
  CHECK(a.model.images[0].points2D.back().point3D_id == resection::kColmapNoPoint);
  CHECK(b.model.images[0].points2D.back().point3D_id == resection::kColmapNoPoint);
  CHECK(a.model.cameras[0].model.params == b.model.cameras[0].model.params);
  for (const auto* read : {&a, &b}) {
    const auto images = resection::colmap_images(read->model);
    REQUIRE(images.images.size() == 6);
    for (std::size_t i = 0; i < 6; ++i) {
      const auto& block = images.images[i];
      INFO("image " << i + 1 << ": " << block.read.error.what());
      REQUIRE(block.read.ok());
      const auto& data = block.read.data;
      CHECK(data.problem.points.size() == truth.obs[i].size() - 1);  // the one without 3D point
      CHECK(*data.colmap_image_id == i + 1);
      const auto r = resection::solve(data.problem, *data.approximation, options());
      REQUIRE(r.usable());
      // The truth within 4.5σ: the camera centre C = −Rᵀt.
      const Eigen::Vector3d C = -(truth.q[i].toRotationMatrix().transpose() * truth.t[i]);
      for (int c = 0; c < 3; ++c)
        CHECK(std::abs(r.estimate.position(c) - C(c)) < 4.5 * r.precision.std_dev(c));
      // COLMAP's pose of the estimate: R_cv·C + t = 0 and R_cv close to the truth's.
      const auto pose = resection::to_colmap(r.estimate);
      CHECK(pose.qvec.angularDistance(truth.q[i]) < 1e-3);
      CHECK((pose.qvec.toRotationMatrix() * r.estimate.position + pose.tvec).norm() < 1e-9);
    }
  }
}

TEST_CASE("colmap: the resected pose is the least-squares optimum of COLMAP's pixels", "[colmap]") {
  // The gradient of Σ|v|², v = COLMAP's SIMPLE_RADIAL pixel of R(q)·X + t minus the 2D point
  // (this file's projection, in COLMAP's parameters), vanishes at the resected pose: to 1e-9 of
  // the scene (20 m) along every axis of the position and 1e-9 rad of the rotation.
  const Truth truth = make_truth(3, 150, 0.8, 2);
  const fs::path dir = scratch("optimum");
  write_binary(truth, dir);
  const auto read = resection::read_colmap(dir.string());
  REQUIRE(read.ok());
  const auto images = resection::colmap_images(read.model);
  auto o = options();
  o.position_tolerance = 1e-10;
  o.angle_tolerance = 1e-13;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& data = images.images[i].read.data;
    const auto r = resection::solve(data.problem, *data.approximation, o);
    REQUIRE(r.usable());
    const auto best = resection::to_colmap(r.estimate);
    auto cost = [&](const Eigen::Vector3d& rot, const Eigen::Vector3d& C) {
      const Eigen::Quaterniond q =
          best.qvec *
          Eigen::Quaterniond(Eigen::AngleAxisd(
              rot.norm(), rot.norm() > 0 ? rot.normalized() : Eigen::Vector3d::UnitX()));
      const Eigen::Vector3d t = -(q.toRotationMatrix() * C);
      double sum = 0;
      for (const auto& ob : truth.obs[i])
        if (ob.point > 0)
          sum += (colmap_pixel(truth, q, t, truth.X[std::size_t(ob.point - 1)]) -
                  Eigen::Vector2d(ob.x, ob.y))
                     .squaredNorm();
      return sum;
    };
    const Eigen::Vector3d C0 = r.estimate.position;
    for (int j = 0; j < 6; ++j) {
      const double h = j < 3 ? 1e-4 : 1e-6;
      Eigen::Vector3d dr = Eigen::Vector3d::Zero(), dc = Eigen::Vector3d::Zero();
      (j < 3 ? dc : dr)(j % 3) = h;
      const double cp = cost(dr, C0 + dc), cm = cost(-dr, C0 - dc), c0 = cost(dr * 0, C0);
      const double step = ((cp - cm) / (2 * h)) / ((cp - 2 * c0 + cm) / (h * h));
      CHECK(std::abs(step) < (j < 3 ? 20e-9 : 1e-9));
    }
  }
}

TEST_CASE("colmap: a 3D point seen twice, an image with too few matches, blunders", "[colmap]") {
  Truth truth = make_truth(3, 100, 0.3, 3);
  // Image 1 sees its first 3D point a second time, a pixel away.
  const auto first = truth.obs[0].front();
  truth.obs[0].push_back({first.x + 1.0, first.y, first.point});
  // Image 2 keeps only two 2D points with a 3D point.
  truth.obs[1].resize(2);
  // Image 3: a blunder of 40 px.
  truth.obs[2][5].x += 40;
  const fs::path dir = scratch("cases");
  write_text(truth, dir);
  const auto read = resection::read_colmap(dir.string());
  REQUIRE(read.ok());
  const auto images = resection::colmap_images(read.model);
  const auto& one = images.images[0].read;
  REQUIRE(one.ok());
  const std::string id = std::to_string(first.point);
  CHECK(one.data.problem.points.front().id == id);
  CHECK(one.data.problem.points.back().id == id + "#2");
  CHECK(resection::solve(one.data.problem, *one.data.approximation, options()).usable());
  const auto& two = images.images[1].read;  // not usable, for want of data: the model is fine
  REQUIRE(two.ok());
  CHECK(two.data.problem.points.size() == 2);
  CHECK(resection::solve(two.data.problem, *two.data.approximation, options()).status ==
        resection::Status::too_few_points);
  const auto& three = images.images[2].read;
  REQUIRE(three.ok());
  const auto snoop =
      resection::data_snooping(three.data.problem, *three.data.approximation, options());
  REQUIRE(snoop.report.usable());
  REQUIRE(snoop.rejected.size() == 1);
  CHECK(snoop.rejected.front().id == std::to_string(truth.obs[2][5].point));
}

TEST_CASE("colmap: written back as read", "[colmap]") {
  const Truth truth = make_truth(4, 60, 0.5, 4);
  for (const bool binary : {false, true}) {
    const fs::path dir = scratch(binary ? "rw_bin" : "rw_txt"),
                   out = scratch(binary ? "rw_bin_out" : "rw_txt_out");
    binary ? write_binary(truth, dir) : write_text(truth, dir);
    const auto a = resection::read_colmap(dir.string());
    REQUIRE(a.ok());
    fs::create_directories(out);
    REQUIRE(resection::write_colmap(a.model, out.string()).empty());
    const auto b = resection::read_colmap(out.string());
    REQUIRE(b.ok());
    CHECK(b.model.binary == binary);
    REQUIRE(b.model.images.size() == a.model.images.size());
    for (std::size_t i = 0; i < a.model.images.size(); ++i) {
      CHECK(b.model.images[i].qvec == a.model.images[i].qvec);
      CHECK(b.model.images[i].tvec == a.model.images[i].tvec);
      CHECK(b.model.images[i].name == a.model.images[i].name);
      REQUIRE(b.model.images[i].points2D.size() == a.model.images[i].points2D.size());
      CHECK(b.model.images[i].points2D.back().point3D_id == resection::kColmapNoPoint);
    }
    REQUIRE(b.model.points.size() == a.model.points.size());
    CHECK(b.model.points[7].xyz == a.model.points[7].xyz);
    CHECK(b.model.cameras[0].model.params == a.model.cameras[0].model.params);
  }
}

TEST_CASE("colmap: truncated and malformed files are errors, never a crash", "[colmap]") {
  const Truth truth = make_truth(2, 40, 0.5, 5);
  const fs::path good = scratch("good");
  write_binary(truth, good);
  for (const char* name : {"cameras.bin", "images.bin", "points3D.bin"}) {
    std::ifstream in(good / name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Every length from 0 to the whole file less one byte, and one byte too many.
    for (std::size_t n = 0; n <= bytes.size(); ++n) {
      const fs::path dir = scratch("cut");
      fs::copy(good, dir);
      std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
      out << (n == bytes.size() ? bytes + "x" : bytes.substr(0, n));
      out.close();
      const auto r = resection::read_colmap(dir.string());
      INFO(name << " cut at " << n);
      REQUIRE_FALSE(r.ok());
      CHECK_THAT(r.error.file, Catch::EndsWith(name));
    }
  }
  // An unknown model id, a model (FOV, 5 parameters) whose count leaves the file misread, a
  // count that no file of this size holds.
  auto patched = [&](const char* name, std::size_t at, std::uint64_t value, int bytes) {
    const fs::path dir = scratch("patched");
    fs::copy(good, dir);
    std::fstream f(dir / name, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(std::streamoff(at));
    for (int k = 0; k < bytes; ++k) f.put(char((value >> (8 * k)) & 0xFF));
    f.close();
    return resection::read_colmap(dir.string());
  };
  CHECK_THAT(patched("cameras.bin", 12, 42, 4).error.message,
             Catch::Contains("camera 1: COLMAP model id 42 is unknown"));
  CHECK_FALSE(patched("cameras.bin", 12, 7, 4).ok());
  CHECK_THAT(patched("images.bin", 0, std::uint64_t(1) << 40, 8).error.message,
             Catch::Contains("truncated, or not a COLMAP file"));
  // Text: a field that is not a number, with its line.
  const fs::path text = scratch("text_bad");
  write_text(truth, text);
  {
    std::ofstream c(text / "cameras.txt");
    c << "# cameras\n1 SIMPLE_RADIAL 1920 1080 1200 960 540 x\n";
  }
  const auto r = resection::read_colmap(text.string());
  CHECK(r.error.line == 2);
  CHECK_THAT(r.error.what(),
             Catch::EndsWith("cameras.txt:2: field 8 (`x`) is not a finite number"));
  CHECK_THAT(resection::read_colmap((text / "nowhere").string()).error.message,
             Catch::Contains("is not a directory"));
}

TEST_CASE("colmap: what a broken model holds is refused, naming the file", "[colmap]") {
  const Truth truth = make_truth(3, 60, 0.5, 6);
  auto edited = [&](const char* name, const std::string& contents, bool append) {
    const fs::path dir = scratch("edited");
    write_text(truth, dir);
    std::ofstream f(dir / name, append ? std::ios::app : std::ios::trunc);
    f << contents;
    f.close();
    return resection::read_colmap(dir.string());
  };
  // Ids used twice: COLMAP keeps one, and the other's pose or position would be lost.
  CHECK_THAT(edited("cameras.txt", "1 SIMPLE_PINHOLE 1920 1080 900 960 540\n", true).error.what(),
             Catch::EndsWith("cameras.txt: camera id 1 is used twice (records 1 and 2)"));
  CHECK_THAT(edited("images.txt", "2 1 0 0 0 0 0 0 1 other.jpg\n\n", true).error.what(),
             Catch::EndsWith("images.txt: image id 2 is used twice (records 2 and 4)"));
  CHECK_THAT(edited("images.txt", "9 1 0 0 0 0 0 0 1 photo 1.jpg\n\n", true).error.what(),
             Catch::EndsWith("images.txt: image name photo 1.jpg is used twice (records 1 and 4)"));
  CHECK_THAT(edited("points3D.txt", "7 100 200 300 1 2 3 0.5\n", true).error.what(),
             Catch::EndsWith("points3D.txt: 3D point id 7 is used twice (records 7 and 61)"));
  // Sizes no image has, ids out of range, a NUL byte, a byte-order mark (accepted).
  CHECK_THAT(edited("cameras.txt", "1 SIMPLE_RADIAL 0 0 1200 960 540 -0.08\n", false).error.what(),
             Catch::Contains("camera 1: its size 0 × 0 px is not that of an image"));
  CHECK_THAT(
      edited("cameras.txt", "1 OPENCV_DISTCOEFFS 1920 1080 1 1 1 1 0 0 0 0\n", false).error.message,
      Catch::Contains("is not a supported COLMAP model (supported: SIMPLE_PINHOLE"));
  CHECK_THAT(edited("images.txt", "1 1 0 0 0 0 0 20 1 a.jpg\n1 1 -2\n", false).error.what(),
             Catch::EndsWith("images.txt:2: field 3 (`-2`) is not a 3D point id (-1: none)"));
  CHECK_THAT(
      edited("cameras.txt", std::string("1 SIMPLE_RADIAL 1920 1080 1200 960\0 540 0\n", 41), false)
          .error.message,
      Catch::Contains("a NUL byte: binary data"));
  CHECK(edited("cameras.txt",
               "\xEF\xBB\xBF# with a BOM\n1 SIMPLE_RADIAL 1920 1080 1200 960.5 540.25 -0.08\n",
               false)
            .ok());
  // A device instead of a file (read without end) is refused before it is read.
  if (fs::exists("/dev/zero")) {
    const fs::path dir = scratch("device");
    write_text(truth, dir);
    fs::remove(dir / "cameras.txt");
    fs::create_symlink("/dev/zero", dir / "cameras.txt");
    CHECK_THAT(resection::read_colmap(dir.string()).error.what(),
               Catch::EndsWith("cameras.txt: is not a regular file"));
  }
}

TEST_CASE("colmap: an identity pose is no pose, a point beyond the model's field is named",
          "[colmap]") {
  Truth truth = make_truth(2, 80, 0.3, 7);
  truth.q[0] = Eigen::Quaterniond::Identity();  // a photo COLMAP has not posed
  truth.t[0].setZero();
  const fs::path dir = scratch("identity");
  write_text(truth, dir);
  const auto read = resection::read_colmap(dir.string());
  REQUIRE(read.ok());
  const auto images = resection::colmap_images(read.model);
  REQUIRE(images.images[0].read.ok());
  CHECK_FALSE(images.images[0].read.data.approximation.has_value());
  const auto r = resection::solve(images.images[0].read.data.problem, options());
  CHECK(r.usable());
  CHECK(r.approximation_source == resection::ApproximationSource::closed_form);
  // A 2D point where SIMPLE_RADIAL with k = −0.08 folds over (beyond r = 1/√(3·0.08) = 2 in
  // normalised units: no ray reaches it).
  Truth folded = make_truth(2, 80, 0.3, 8);
  folded.obs[1].front().x = folded.cx + 6 * folded.f;
  const fs::path dir2 = scratch("folded");
  write_text(folded, dir2);
  const auto read2 = resection::read_colmap(dir2.string());
  REQUIRE(read2.ok());
  const auto images2 = resection::colmap_images(read2.model);
  REQUIRE_FALSE(images2.images[1].read.ok());
  CHECK_THAT(images2.images[1].read.error.message,
             Catch::Contains("where the camera model cannot be inverted"));
}
