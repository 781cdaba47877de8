// libFuzzer target for the BVH reader, with small caps. Whatever it accepts must also survive
// the writer: written back and re-read, the skeleton and frame count must come back the same.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "engine/bvh_reader.h"
#include "engine/bvh_writer.h"

namespace {

[[noreturn]] void die(const char* what, const std::string& detail) {
  std::fprintf(stderr, "p2m_fuzz_bvh: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace p2m::engine;
  BvhReadOptions caps;
  caps.max_file_bytes = 1u << 20;
  caps.max_joints = 64;
  caps.max_frames = 1000;
  caps.max_samples = 1u << 16;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto clip = parse_bvh(text, "fuzz.bvh", caps);
  if (!clip) {
    // Every failure is one line in the project's format, naming the source.
    const std::string& m = clip.message();
    if (m.rfind("fuzz.bvh", 0) != 0 || m.find('\n') != std::string::npos) die("badly formed message", m);
    return 0;
  }
  const std::string written = write_bvh_string(clip->skeleton, clip->motion);
  auto back = parse_bvh(written, "written.bvh");
  if (!back) die("the writer's output does not read back", back.message());
  if (back->skeleton.joint_count() != clip->skeleton.joint_count() ||
      back->skeleton.parents() != clip->skeleton.parents() || back->motion.frame_count() != clip->motion.frame_count())
    die("the writer's output reads back differently", written.substr(0, 2000));
  return 0;
}
