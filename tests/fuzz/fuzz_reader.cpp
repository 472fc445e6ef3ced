// libFuzzer target: the observation-file reader on arbitrary bytes.
//
// Invariants checked on every input (a violation aborts, which libFuzzer reports):
//  - a refused file has an error of kind parse, a message, and a line number within the file;
//  - an accepted file has at least 3 control points, finite photo and ground coordinates, and
//    every point's line number within the file.
// Crashes, leaks and undefined behaviour are caught by the sanitizers it is built with.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <resection/io.hpp>
#include <string_view>

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(bytes), size);
  const resection::ReadResult r = resection::parse_observations(text, "fuzz.txt");
  int lines = 1;
  for (const char c : text) lines += (c == '\n' || c == '\r') ? 1 : 0;
  if (!r.ok()) {
    require(r.error.kind == resection::ReadError::Kind::parse);
    require(!r.error.message.empty());
    require(r.error.line >= 1 && r.error.line <= lines);
    require(r.error.what().find("fuzz.txt:") == 0);
    return 0;
  }
  const auto& pb = r.data.problem;
  require(pb.points.size() >= 3);
  require(std::isfinite(pb.interior.f) && pb.interior.f != 0);
  for (const auto* list : {&pb.points, &pb.check_points})
    for (const auto& p : *list) {
      require(p.image.allFinite() && p.ground.allFinite());
      require(p.line >= 1 && p.line <= lines);
      require(!p.id.empty());
    }
  return 0;
}
