#pragma once
/// \file impl/colmap_inl.hpp
/// The definitions of colmap.hpp: COLMAP's text and binary model files read and written (the
/// layout of src/colmap/scene/reconstruction_io.cc: little-endian, cameras as camera_id u32,
/// model_id i32, width u64, height u64, params f64[]; images as image_id u32, qvec f64[4], tvec
/// f64[3], camera_id u32, a NUL-terminated name, num_points2D u64, then x f64, y f64,
/// point3D_id u64 each; points as point3D_id u64, xyz f64[3], rgb u8[3], error f64,
/// track_length u64, then image_id u32, point2D_idx u32 each), and the images as problems.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "../colmap.hpp"
#include "../conventions.hpp"
#include "../detail/format.hpp"

namespace resection {
namespace detail {

/// A COLMAP file's error: the file, the line (0 for a binary file) and the message.
inline ReadError colmap_error(const std::string& file, int line, std::string message) {
  return ReadError{ReadError::Kind::parse, file, line, std::move(message)};
}

/// The whole file `path` into `out`; false when it cannot be read.
inline bool read_whole_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

/// Little-endian values read from a byte buffer, each checked against its end (read the bytes
/// one by one, so that the host's byte order does not matter).
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool at_end() const { return pos_ == bytes_.size(); }

  bool u64(std::uint64_t& v) { return unsigned_value(8, v); }
  bool u32(std::uint32_t& v) {
    std::uint64_t w = 0;
    if (!unsigned_value(4, w)) return false;
    v = std::uint32_t(w);
    return true;
  }
  bool i32(std::int32_t& v) {
    std::uint32_t w = 0;
    if (!u32(w)) return false;
    std::memcpy(&v, &w, 4);
    return true;
  }
  bool u8(std::uint8_t& v) {
    if (remaining() < 1) return false;
    v = std::uint8_t(bytes_[pos_++]);
    return true;
  }
  bool f64(double& v) {
    std::uint64_t w = 0;
    if (!u64(w)) return false;
    std::memcpy(&v, &w, 8);
    return true;
  }
  /// A NUL-terminated string (the NUL consumed).
  bool cstring(std::string& s) {
    const std::size_t end = bytes_.find('\0', pos_);
    if (end == std::string_view::npos) return false;
    s.assign(bytes_.substr(pos_, end - pos_));
    pos_ = end + 1;
    return true;
  }

 private:
  bool unsigned_value(int n, std::uint64_t& v) {
    if (remaining() < std::size_t(n)) return false;
    v = 0;
    for (int k = n - 1; k >= 0; --k) v = (v << 8) | std::uint8_t(bytes_[pos_ + std::size_t(k)]);
    pos_ += std::size_t(n);
    return true;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

/// Little-endian values appended to a byte buffer.
class ByteWriter {
 public:
  void u64(std::uint64_t v) { unsigned_value(8, v); }
  void u32(std::uint32_t v) { unsigned_value(4, v); }
  void i32(std::int32_t v) {
    std::uint32_t w = 0;
    std::memcpy(&w, &v, 4);
    u32(w);
  }
  void u8(std::uint8_t v) { out_.push_back(char(v)); }
  void f64(double v) {
    std::uint64_t w = 0;
    std::memcpy(&w, &v, 8);
    u64(w);
  }
  void cstring(const std::string& s) {
    out_ += s;
    out_.push_back('\0');
  }
  const std::string& bytes() const { return out_; }

 private:
  void unsigned_value(int n, std::uint64_t v) {
    for (int k = 0; k < n; ++k) out_.push_back(char((v >> (8 * k)) & 0xFF));
  }
  std::string out_;
};

/// The largest image side accepted [px]: beyond it (a width of 2⁶³ read from a broken file) the
/// grid's coordinates lose their digits.
inline constexpr std::uint64_t kMaxImageSide = 1000000;

/// Why camera `cam`'s size is not one an image has (0, or over kMaxImageSide), or empty.
inline std::string camera_size_error(const ColmapCamera& cam) {
  if (cam.width > 0 && cam.height > 0 && cam.width <= kMaxImageSide && cam.height <= kMaxImageSide)
    return {};
  return "camera " + std::to_string(cam.id) + ": its size " + std::to_string(cam.width) + " × " +
         std::to_string(cam.height) + " px is not that of an image (1 to " +
         std::to_string(kMaxImageSide) + " px a side)";
}

/// A camera of cameras.bin; the message of an error, or empty.
inline std::string read_binary_camera(ByteReader& r, ColmapCamera& cam) {
  std::int32_t model_id = 0;
  if (!r.u32(cam.id) || !r.i32(model_id) || !r.u64(cam.width) || !r.u64(cam.height))
    return "truncated";
  const CameraModelInfo* m = find_colmap_model(model_id);
  if (m == nullptr)
    return "camera " + std::to_string(cam.id) + ": COLMAP model id " + std::to_string(model_id) +
           " is unknown (supported: " + camera_model_names(true) + ")";
  std::vector<double> params(std::size_t(m->counts[0]));  // one count each
  for (double& p : params)
    if (!r.f64(p)) return "truncated";
  const std::string error = make_camera_model(m->name, params, cam.model);
  if (!error.empty()) return "camera " + std::to_string(cam.id) + ": " + error;
  return camera_size_error(cam);
}

/// An image of images.bin; the message of an error, or empty.
inline std::string read_binary_image(ByteReader& r, ColmapImage& img) {
  std::uint64_t n = 0;
  if (!r.u32(img.id) || !r.f64(img.qvec(0)) || !r.f64(img.qvec(1)) || !r.f64(img.qvec(2)) ||
      !r.f64(img.qvec(3)) || !r.f64(img.tvec(0)) || !r.f64(img.tvec(1)) || !r.f64(img.tvec(2)) ||
      !r.u32(img.camera_id) || !r.cstring(img.name) || !r.u64(n))
    return "truncated";
  if (!img.qvec.allFinite() || !img.tvec.allFinite())
    return "image " + std::to_string(img.id) + ": its qvec or tvec is not finite";
  if (n > r.remaining() / 24) return "truncated (" + std::to_string(n) + " 2D points announced)";
  img.points2D.resize(std::size_t(n));
  for (std::size_t k = 0; k < img.points2D.size(); ++k) {
    auto& p = img.points2D[k];
    if (!r.f64(p.xy(0)) || !r.f64(p.xy(1)) || !r.u64(p.point3D_id)) return "truncated";
    if (!p.xy.allFinite())
      return "image " + std::to_string(img.id) + ": its 2D point " + std::to_string(k) +
             " is not finite";
  }
  return {};
}

/// A point of points3D.bin; the message of an error, or empty.
inline std::string read_binary_point(ByteReader& r, ColmapPoint3D& p) {
  std::uint64_t n = 0;
  if (!r.u64(p.id) || !r.f64(p.xyz(0)) || !r.f64(p.xyz(1)) || !r.f64(p.xyz(2)) || !r.u8(p.rgb[0]) ||
      !r.u8(p.rgb[1]) || !r.u8(p.rgb[2]) || !r.f64(p.error) || !r.u64(n))
    return "truncated";
  if (!p.xyz.allFinite() || !std::isfinite(p.error))
    return "3D point " + std::to_string(p.id) + ": its X Y Z or error is not finite";
  if (n > r.remaining() / 8) return "truncated (a track of " + std::to_string(n) + " announced)";
  p.track.resize(std::size_t(n));
  for (auto& t : p.track)
    if (!r.u32(t.image_id) || !r.u32(t.point2D_idx)) return "truncated";
  return {};
}

/// The records of one binary file: a u64 count, then `read` of each (at least min_bytes each:
/// a count that the file cannot hold is refused before anything is allocated). What is wrong
/// names the record and the byte it starts at.
template <class T, class ReadOne>
ReadError read_binary_records(const std::string& path, const char* what, std::vector<T>& out,
                              std::size_t min_bytes, ReadOne read_one) {
  std::string bytes;
  if (!read_whole_file(path, bytes))
    return ReadError{ReadError::Kind::io, path, 0, "cannot be read"};
  ByteReader r(bytes);
  std::uint64_t n = 0;
  if (!r.u64(n))
    return colmap_error(path, 0, "truncated at byte 0: no count of " + std::string(what));
  if (n > r.remaining() / min_bytes)
    return colmap_error(path, 0,
                        "announces " + std::to_string(n) + " " + what + " in " +
                            std::to_string(bytes.size()) +
                            " bytes: truncated, or not a COLMAP file");
  out.resize(std::size_t(n));
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t start = r.offset();
    const std::string e = read_one(r, out[k]);
    if (!e.empty())
      return colmap_error(path, 0,
                          "record " + std::to_string(k + 1) + " of " + std::to_string(n) + " " +
                              what + " (from byte " + std::to_string(start) + "): " + e);
  }
  if (!r.at_end())
    return colmap_error(path, 0,
                        std::to_string(r.remaining()) + " bytes after the last of the " +
                            std::to_string(n) + " " + what + ": not a COLMAP file of this layout");
  return {};
}

/// The whitespace-separated fields of a text line.
inline void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

/// A number of a text field (the whole field); false when it is not one.
template <typename T>
bool field_number(std::string_view f, T& v) {
  const char* first = f.data();
  const char* last = f.data() + f.size();
  if constexpr (std::is_floating_point<T>::value) {
    const auto r = std::from_chars(first, last, v, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == last && std::isfinite(v);
  } else {
    const auto r = std::from_chars(first, last, v);
    return r.ec == std::errc() && r.ptr == last;
  }
}

/// The data lines of a text file (comments `#` skipped, and blank lines unless keep_blank),
/// each with its line number and text, passed to `take(fields, number, line)`, which returns an
/// error message or empty.
template <class Take>
ReadError read_text_lines(const std::string& path, Take take, bool keep_blank = false) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return ReadError{ReadError::Kind::io, path, 0, "cannot be read"};
  std::string line;
  std::vector<std::string_view> fields;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM
    if (line.find('\0') != std::string::npos)
      return colmap_error(path, number, "a NUL byte: binary data, not COLMAP's text format");
    split_fields(line, fields);
    if (fields.empty() ? !keep_blank : fields[0][0] == '#') continue;
    const std::string e = take(fields, number, std::string_view(line));
    if (!e.empty()) return colmap_error(path, number, e);
  }
  if (in.bad()) return ReadError{ReadError::Kind::io, path, number, "cannot be read"};
  return {};
}

/// "field K (`TEXT`) is not …" for messages: a finite number, or a whole number of the range
/// of `what` (the field's type, or `kind` when given: "a 3D point id (-1: none)", …).
inline std::string not_a_number(std::size_t k, std::string_view f, const char* kind = nullptr) {
  return "field " + std::to_string(k + 1) + " (`" + std::string(f) + "`) is not " +
         (kind != nullptr ? kind : "a finite number");
}
inline constexpr const char* kId32 = "a whole number from 0 to 4294967295";
inline constexpr const char* kId64 = "a whole number from 0 to 18446744073709551614";

/// cameras.txt: CAMERA_ID MODEL WIDTH HEIGHT PARAMS[].
inline ReadError read_text_cameras(const std::string& path, std::vector<ColmapCamera>& out) {
  return read_text_lines(path, [&](const auto& f, int, std::string_view) -> std::string {
    if (f.size() < 4) return "a camera needs CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]";
    ColmapCamera cam;
    if (!field_number(f[0], cam.id)) return not_a_number(0, f[0], kId32);
    if (!field_number(f[2], cam.width)) return not_a_number(2, f[2], kId64);
    if (!field_number(f[3], cam.height)) return not_a_number(3, f[3], kId64);
    std::vector<double> params;
    for (std::size_t k = 4; k < f.size(); ++k) {
      double v = 0;
      if (!field_number(f[k], v)) return not_a_number(k, f[k]);
      params.push_back(v);
    }
    const CameraModelInfo* m = find_camera_model(f[1]);
    if (m == nullptr || m->colmap_id < 0)  // OPENCV_DISTCOEFFS is not COLMAP's
      return "camera " + std::to_string(cam.id) + ": `" + std::string(f[1]) +
             "` is not a supported COLMAP model (supported: " + camera_model_names(true) + ")";
    if (std::string e = camera_size_error(cam); !e.empty()) return e;
    const std::string e = make_camera_model(f[1], params, cam.model);
    if (!e.empty()) return "camera " + std::to_string(cam.id) + ": " + e;
    out.push_back(std::move(cam));
    return {};
  });
}

/// images.txt: per image a line IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME, then a line of
/// POINTS2D[] as (X, Y, POINT3D_ID), POINT3D_ID −1 for none.
inline ReadError read_text_images(const std::string& path, std::vector<ColmapImage>& out) {
  bool points_next = false;
  return read_text_lines(
      path,
      [&](const auto& f, int, std::string_view line) -> std::string {
        if (f.empty() && !points_next) return {};  // a blank line between images
        if (points_next) {
          points_next = false;
          auto& img = out.back();
          if (f.size() % 3 != 0)
            return "image " + std::to_string(img.id) + ": its POINTS2D line has " +
                   std::to_string(f.size()) + " fields, not a multiple of 3 (X Y POINT3D_ID)";
          img.points2D.resize(f.size() / 3);
          for (std::size_t k = 0; k < f.size(); k += 3) {
            auto& p = img.points2D[k / 3];
            std::int64_t id = 0;
            if (!field_number(f[k], p.xy(0))) return not_a_number(k, f[k]);
            if (!field_number(f[k + 1], p.xy(1))) return not_a_number(k + 1, f[k + 1]);
            if (!field_number(f[k + 2], id) || id < -1)
              return not_a_number(k + 2, f[k + 2], "a 3D point id (-1: none)");
            p.point3D_id = id < 0 ? kColmapNoPoint : std::uint64_t(id);
          }
          return {};
        }
        if (f.size() < 10)
          return "an image needs IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME (then a line of its "
                 "2D points)";
        ColmapImage img;
        if (!field_number(f[0], img.id)) return not_a_number(0, f[0], kId32);
        for (std::size_t k = 0; k < 4; ++k)
          if (!field_number(f[1 + k], img.qvec(Eigen::Index(k))))
            return not_a_number(1 + k, f[1 + k]);
        for (std::size_t k = 0; k < 3; ++k)
          if (!field_number(f[5 + k], img.tvec(Eigen::Index(k))))
            return not_a_number(5 + k, f[5 + k]);
        if (!field_number(f[8], img.camera_id)) return not_a_number(8, f[8], kId32);
        // The name: the rest of the line (it may hold spaces).
        img.name = std::string(line.substr(std::size_t(f[9].data() - line.data())));
        while (!img.name.empty() && (img.name.back() == '\r' || img.name.back() == ' '))
          img.name.pop_back();
        out.push_back(std::move(img));
        points_next = true;
        return {};
      },
      true);  // blank lines kept: COLMAP writes one for an image without 2D points
}

/// points3D.txt: POINT3D_ID X Y Z R G B ERROR TRACK[] as (IMAGE_ID, POINT2D_IDX).
inline ReadError read_text_points(const std::string& path, std::vector<ColmapPoint3D>& out) {
  return read_text_lines(path, [&](const auto& f, int, std::string_view) -> std::string {
    if (f.size() < 8 || (f.size() - 8) % 2 != 0)
      return "a 3D point needs POINT3D_ID X Y Z R G B ERROR and pairs IMAGE_ID POINT2D_IDX";
    ColmapPoint3D p;
    if (!field_number(f[0], p.id) || p.id == kColmapNoPoint) return not_a_number(0, f[0], kId64);
    for (std::size_t k = 0; k < 3; ++k)
      if (!field_number(f[1 + k], p.xyz(Eigen::Index(k)))) return not_a_number(1 + k, f[1 + k]);
    for (std::size_t k = 0; k < 3; ++k) {
      unsigned v = 0;
      if (!field_number(f[4 + k], v) || v > 255)
        return not_a_number(4 + k, f[4 + k], "a colour value from 0 to 255");
      p.rgb[k] = std::uint8_t(v);
    }
    if (!field_number(f[7], p.error)) return not_a_number(7, f[7]);
    for (std::size_t k = 8; k < f.size(); k += 2) {
      ColmapTrackElement t;
      if (!field_number(f[k], t.image_id)) return not_a_number(k, f[k], kId32);
      if (!field_number(f[k + 1], t.point2D_idx)) return not_a_number(k + 1, f[k + 1], kId32);
      p.track.push_back(t);
    }
    out.push_back(std::move(p));
    return {};
  });
}

/// The first key that two records share (sorted copies of the keys: O(n log n)), as "KEY is
/// used twice (records A and B)", or empty.
template <typename Key>
std::string first_shared(std::vector<std::pair<Key, std::size_t>> keys, const char* what) {
  std::sort(keys.begin(), keys.end());
  for (std::size_t k = 1; k < keys.size(); ++k)
    if (keys[k].first == keys[k - 1].first) {
      std::ostringstream os;
      os << what << " " << keys[k].first << " is used twice (records " << keys[k - 1].second + 1
         << " and " << keys[k].second + 1 << ")";
      return os.str();
    }
  return {};
}

/// A camera id, an image id, an image name or a 3D point id used twice: an error (COLMAP keeps
/// one of them, and the other's pose or position would be lost).
inline ReadError duplicate_ids(const ColmapModel& m, const std::string& cameras,
                               const std::string& images, const std::string& points) {
  std::vector<std::pair<std::uint32_t, std::size_t>> c, i;
  std::vector<std::pair<std::string, std::size_t>> names;
  std::vector<std::pair<std::uint64_t, std::size_t>> p;
  for (std::size_t k = 0; k < m.cameras.size(); ++k) c.emplace_back(m.cameras[k].id, k);
  for (std::size_t k = 0; k < m.images.size(); ++k) {
    i.emplace_back(m.images[k].id, k);
    names.emplace_back(m.images[k].name, k);
  }
  for (std::size_t k = 0; k < m.points.size(); ++k) p.emplace_back(m.points[k].id, k);
  std::string e = first_shared(std::move(c), "camera id");
  if (!e.empty()) return colmap_error(cameras, 0, e);
  if (!(e = first_shared(std::move(i), "image id")).empty()) return colmap_error(images, 0, e);
  if (!(e = first_shared(std::move(names), "image name")).empty())
    return colmap_error(images, 0, e);
  if (!(e = first_shared(std::move(p), "3D point id")).empty()) return colmap_error(points, 0, e);
  return {};
}

}  // namespace detail

RESECTION_INLINE ColmapRead read_colmap(const std::string& dir) {
  namespace fs = std::filesystem;
  ColmapRead out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    out.error = ReadError{ReadError::Kind::io, dir, 0, "is not a directory"};
    return out;
  }
  auto& m = out.model;
  m.binary = fs::exists(fs::path(dir) / "cameras.bin", ec);
  const char* ext = m.binary ? ".bin" : ".txt";
  const std::string cameras = (fs::path(dir) / (std::string("cameras") + ext)).string();
  const std::string images = (fs::path(dir) / (std::string("images") + ext)).string();
  const std::string points = (fs::path(dir) / (std::string("points3D") + ext)).string();
  for (const auto& f : {cameras, images, points}) {
    if (!fs::exists(f, ec)) {
      out.error = ReadError{ReadError::Kind::io, f, 0,
                            "does not exist (a COLMAP model is cameras, images and points3D, "
                            "all .bin or all .txt)"};
      return out;
    }
    if (!fs::is_regular_file(f, ec)) {  // a device or a pipe would be read without end
      out.error = ReadError{ReadError::Kind::io, f, 0, "is not a regular file"};
      return out;
    }
  }
  if (m.binary) {
    out.error =
        detail::read_binary_records(cameras, "cameras", m.cameras, 24, detail::read_binary_camera);
    if (out.ok())
      out.error =
          detail::read_binary_records(images, "images", m.images, 73, detail::read_binary_image);
    if (out.ok())
      out.error =
          detail::read_binary_records(points, "3D points", m.points, 51, detail::read_binary_point);
  } else {
    out.error = detail::read_text_cameras(cameras, m.cameras);
    if (out.ok()) out.error = detail::read_text_images(images, m.images);
    if (out.ok()) out.error = detail::read_text_points(points, m.points);
  }
  if (out.ok()) out.error = detail::duplicate_ids(m, cameras, images, points);
  return out;
}

namespace detail {

/// cameras, images and points3D as COLMAP's text files.
inline void colmap_text(const ColmapModel& m, std::string& cameras, std::string& images,
                        std::string& points) {
  std::ostringstream c, i, p;
  for (auto* s : {&c, &i, &p}) s->precision(17);
  c << "# Camera list with one line of data per camera:\n"
       "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: "
    << m.cameras.size() << "\n";
  for (const auto& cam : m.cameras) {
    c << cam.id << " " << cam.model.info->name << " " << cam.width << " " << cam.height;
    for (const double v : cam.model.params) c << " " << v;
    c << "\n";
  }
  i << "# Image list with two lines of data per image:\n"
       "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
       "#   POINTS2D[] as (X, Y, POINT3D_ID)\n# Number of images: "
    << m.images.size() << "\n";
  for (const auto& img : m.images) {
    i << img.id;
    for (int k = 0; k < 4; ++k) i << " " << img.qvec(k);
    for (int k = 0; k < 3; ++k) i << " " << img.tvec(k);
    i << " " << img.camera_id << " " << img.name << "\n";
    for (std::size_t k = 0; k < img.points2D.size(); ++k) {
      const auto& q = img.points2D[k];
      i << (k > 0 ? " " : "") << q.xy(0) << " " << q.xy(1) << " ";
      if (q.point3D_id == kColmapNoPoint)
        i << -1;
      else
        i << q.point3D_id;
    }
    i << "\n";
  }
  p << "# 3D point list with one line of data per point:\n"
       "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
       "# Number of points: "
    << m.points.size() << "\n";
  for (const auto& q : m.points) {
    p << q.id << " " << q.xyz(0) << " " << q.xyz(1) << " " << q.xyz(2) << " " << int(q.rgb[0])
      << " " << int(q.rgb[1]) << " " << int(q.rgb[2]) << " " << q.error;
    for (const auto& t : q.track) p << " " << t.image_id << " " << t.point2D_idx;
    p << "\n";
  }
  cameras = c.str(), images = i.str(), points = p.str();
}

/// cameras, images and points3D as COLMAP's binary files.
inline void colmap_binary(const ColmapModel& m, std::string& cameras, std::string& images,
                          std::string& points) {
  ByteWriter c, i, p;
  c.u64(m.cameras.size());
  for (const auto& cam : m.cameras) {
    c.u32(cam.id);
    c.i32(cam.model.info->colmap_id);
    c.u64(cam.width);
    c.u64(cam.height);
    for (const double v : cam.model.params) c.f64(v);
  }
  i.u64(m.images.size());
  for (const auto& img : m.images) {
    i.u32(img.id);
    for (int k = 0; k < 4; ++k) i.f64(img.qvec(k));
    for (int k = 0; k < 3; ++k) i.f64(img.tvec(k));
    i.u32(img.camera_id);
    i.cstring(img.name);
    i.u64(img.points2D.size());
    for (const auto& q : img.points2D) {
      i.f64(q.xy(0));
      i.f64(q.xy(1));
      i.u64(q.point3D_id);
    }
  }
  p.u64(m.points.size());
  for (const auto& q : m.points) {
    p.u64(q.id);
    for (int k = 0; k < 3; ++k) p.f64(q.xyz(k));
    for (const auto b : q.rgb) p.u8(b);
    p.f64(q.error);
    p.u64(q.track.size());
    for (const auto& t : q.track) {
      p.u32(t.image_id);
      p.u32(t.point2D_idx);
    }
  }
  cameras = c.bytes(), images = i.bytes(), points = p.bytes();
}

}  // namespace detail

RESECTION_INLINE std::string write_colmap(const ColmapModel& model, const std::string& dir) {
  namespace fs = std::filesystem;
  std::string files[3];
  if (model.binary)
    detail::colmap_binary(model, files[0], files[1], files[2]);
  else
    detail::colmap_text(model, files[0], files[1], files[2]);
  const char* ext = model.binary ? ".bin" : ".txt";
  const char* names[3] = {"cameras", "images", "points3D"};
  for (int k = 0; k < 3; ++k) {
    const std::string path = (fs::path(dir) / (std::string(names[k]) + ext)).string();
    std::ofstream out(path, std::ios::binary);
    out << files[k];
    if (!out.flush()) return path + ": cannot be written";
  }
  return {};
}

namespace detail {

/// The position of each 3D point id in model.points, sorted by id (for the lookup of a 2D
/// point's 3D point in O(log n)).
inline std::vector<std::pair<std::uint64_t, std::size_t>> point_index(const ColmapModel& m) {
  std::vector<std::pair<std::uint64_t, std::size_t>> idx(m.points.size());
  for (std::size_t k = 0; k < m.points.size(); ++k) idx[k] = {m.points[k].id, k};
  std::sort(idx.begin(), idx.end());
  return idx;
}

/// Image `img` of the model as a problem (see colmap_images()); the message of an error, or
/// empty.
inline std::string colmap_image_problem(
    const ColmapModel& m, const ColmapImage& img,
    const std::vector<std::pair<std::uint64_t, std::size_t>>& points, const ColmapProblemOptions& o,
    ObservationFile& data) {
  const auto cam = std::find_if(m.cameras.begin(), m.cameras.end(),
                                [&](const ColmapCamera& c) { return c.id == img.camera_id; });
  if (cam == m.cameras.end())
    return "its camera " + std::to_string(img.camera_id) + " is not in the cameras file";
  const PixelGrid grid{double(cam->width), double(cam->height), o.pixel_size};
  data.pixels = grid;
  data.camera = cam->model;
  data.problem.interior = cam->model.interior(grid);
  data.problem.image_sigma.setConstant(o.sigma_px * o.pixel_size);
  data.problem.sigma_given = true;
  data.allow_upward_view = true;
  data.colmap_image_id = img.id;
  ColmapPose<double> pose;
  pose.qvec = Eigen::Quaterniond(img.qvec(0), img.qvec(1), img.qvec(2), img.qvec(3));
  pose.tvec = img.tvec;
  if (!img.qvec.allFinite() || !img.tvec.allFinite()) return "its qvec or tvec is not finite";
  if (!(pose.qvec.norm() > 0)) return "its qvec is zero";
  // The identity (qvec 1 0 0 0, tvec 0) is the pose of a photo that has none: the closed-form
  // start takes its place.
  if (!(img.qvec == Eigen::Vector4d(1, 0, 0, 0) && img.tvec.isZero(0)))
    data.approximation = from_colmap_pose(pose);
  std::vector<std::uint64_t> seen;  // the 3D point of each control point
  for (std::size_t k = 0; k < img.points2D.size(); ++k) {
    const auto& p2 = img.points2D[k];
    if (p2.point3D_id == kColmapNoPoint) continue;
    const auto it = std::lower_bound(points.begin(), points.end(),
                                     std::make_pair(p2.point3D_id, std::size_t(0)));
    if (it == points.end() || it->first != p2.point3D_id)
      return "its 2D point " + std::to_string(k) + " sees 3D point " +
             std::to_string(p2.point3D_id) + ", which is not in the points3D file";
    ControlPoint<double> c;
    c.id = std::to_string(p2.point3D_id);
    c.image = cam->model.photo(grid, p2.xy);
    if (!undistort(data.problem.interior, c.image).allFinite())
      return "its 2D point " + std::to_string(k) + " (3D point " + c.id + ") at (" +
             format_number(p2.xy(0)) + ", " + format_number(p2.xy(1)) + ") px lies " +
             kBeyondCameraField;
    c.ground = m.points[it->second].xyz;
    data.problem.points.push_back(std::move(c));
    data.uses.push_back(PointUse::control);
    seen.push_back(p2.point3D_id);
  }
  // A 3D point seen twice in one image: two observations, the second named `ID#2`.
  std::vector<std::size_t> order(seen.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return seen[a] < seen[b]; });
  int sighting = 1;  // of the current 3D point, in the order of the 2D points
  for (std::size_t k = 1; k < order.size(); ++k) {
    sighting = seen[order[k]] == seen[order[k - 1]] ? sighting + 1 : 1;
    if (sighting > 1) data.problem.points[order[k]].id += "#" + std::to_string(sighting);
  }
  // Fewer than 3 matches: a problem still, which solve() reports as too_few_points (the photo
  // is not usable; the model is not broken).
  if (data.problem.points.size() < 3) return {};
  const Validation v = validate(data.problem);
  return v.ok ? std::string() : v.message;
}

}  // namespace detail

RESECTION_INLINE ImagesResult colmap_images(const ColmapModel& model,
                                            const ColmapProblemOptions& options) {
  ImagesResult out;
  const auto points = detail::point_index(model);
  out.images.resize(model.images.size());
  for (std::size_t k = 0; k < model.images.size(); ++k) {
    const ColmapImage& img = model.images[k];
    ImageBlock& block = out.images[k];
    block.name = img.name;
    const std::string e =
        detail::colmap_image_problem(model, img, points, options, block.read.data);
    if (!e.empty())
      block.read.error = detail::colmap_error(
          std::string(), 0,
          "image " + std::to_string(img.id) + " (" + img.name + ") of the images file: " + e);
  }
  return out;
}

}  // namespace resection
