// The model file evolves: a small file of every version this build reads is kept in
// tests/data/models/ and must load and retarget; versions outside the range are refused with a
// message naming the version and what to do.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/clip_io.h"
#include "retarget/model_file.h"
#include "tests/test_paths.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

std::string fixture_path(uint32_t version) { return test::fixture("models/v" + std::to_string(version) + ".p2m"); }

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

std::vector<uint8_t> with_version(std::vector<uint8_t> bytes, uint32_t version) {
  std::memcpy(bytes.data() + 8, &version, 4);
  return bytes;
}

// The run a fixture holds: the project's own samples (never shared data: the file is committed),
// one step so that every section (Adam state, history, pools) is filled, and networks cut down
// (one layer, kernel 1, narrow pose critic) so the file stays small.
TrainerInputs fixture_inputs() {
  TrainerInputs in;
  in.source_clips.push_back(test::sample_clip("dog_walk_short.bvh"));
  in.target_poses.push_back(test::sample_clip("trex_poses.bvh"));
  in.source_clips[0].source = "samples/dog_walk_short.bvh";  // not this checkout's absolute path
  in.target_poses[0].source = "samples/trex_poses.bvh";
  in.model.layers = 1;
  in.model.kernel_size = 1;
  in.model.pose_joint_features = 4;
  in.model.pose_whole_hidden = 4;
  in.train.batch_size = 2;
  in.train.window = 16;
  in.train.history_size = 2;
  in.train.threads = 1;
  in.train.seed = 5;
  return in;
}

}  // namespace

// Not a test: writes the current version's file when asked (skipped otherwise, and not listed):
//   P2M_WRITE_MODEL_FIXTURE=tests/data/models build/bin/p2m_retarget_tests --no-skip -tc='write the model file*'
// Run it when kModelVersion is bumped, and commit the new tests/data/models/v<version>.p2m.
TEST_CASE("write the model file of the current version" * doctest::skip()) {
  const char* dir = std::getenv("P2M_WRITE_MODEL_FIXTURE");
  REQUIRE_MESSAGE(dir, "set P2M_WRITE_MODEL_FIXTURE to the folder to write into");
  auto t = test::make_trainer(fixture_inputs());
  REQUIRE(t->step());
  const std::string path = std::string(dir) + "/v" + std::to_string(kModelVersion) + ".p2m";
  REQUIRE(t->save(path));
  MESSAGE("wrote " << path);
}

TEST_CASE("every model file version this build reads has a kept file, and each loads and retargets") {
  const engine::Clip clip = test::sample_clip("dog_walk_short.bvh");
  for (uint32_t v = kOldestModelVersion; v <= kModelVersion; ++v) {
    CAPTURE(v);
    const std::string path = fixture_path(v);
    REQUIRE_MESSAGE(std::filesystem::exists(path), "keep a file of every readable version: " << path);
    CHECK(std::filesystem::file_size(path) < (1u << 20));
    auto model = Trainer::load_model(path);
    REQUIRE_MESSAGE(model, model.message());
    CHECK((*model)->step_count() == 1);
    CHECK((*model)->history().size() == 1);
    auto out = (*model)->retarget(clip);
    REQUIRE_MESSAGE(out, out.message());
    CHECK(out->skeleton.joint_count() == (*model)->target_skeleton().joint_count());
    CHECK(out->motion.frame_count() > 0);
    bool finite = true;
    for (int f = 0; f < out->motion.frame_count(); ++f)
      for (int j = 0; j < out->skeleton.joint_count(); ++j) {
        const engine::Vec3 p = out->motion.translation(f, j);
        finite = finite && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
      }
    CHECK(finite);
  }
}

TEST_CASE("the current version's kept file re-encodes to the same bytes") {
  // A layout change that forgot to bump kModelVersion shows up here.
  const std::vector<uint8_t> bytes = read_bytes(fixture_path(kModelVersion));
  auto m = decode_model(bytes, "v.p2m");
  REQUIRE_MESSAGE(m, m.message());
  CHECK(encode_model(*m) == bytes);
}

TEST_CASE("a model file newer than this build is refused with its version and what to do") {
  const std::vector<uint8_t> bytes = with_version(read_bytes(fixture_path(kModelVersion)), kModelVersion + 1);
  auto m = decode_model(bytes, "new.p2m");
  REQUIRE_FALSE(m);
  const std::string v = std::to_string(kModelVersion + 1);
  CHECK(m.message().rfind("new.p2m: model file version " + v + " is newer than this build reads: open it with the p2m "
                          "that wrote it, or train the model again with this one (p2m train); expected version",
                          0) == 0);
  CHECK(m.message().find("found version " + v) != std::string::npos);
}

TEST_CASE("a model file older than this build reads is refused with its version and what to do") {
  const std::vector<uint8_t> bytes = with_version(read_bytes(fixture_path(kOldestModelVersion)), kOldestModelVersion - 1);
  auto m = decode_model(bytes, "old.p2m");
  REQUIRE_FALSE(m);
  const std::string v = std::to_string(kOldestModelVersion - 1);
  CHECK(m.message().rfind("old.p2m: model file version " + v + " is older than this build reads: train the model again "
                          "(p2m train), or open it with an older p2m; expected version",
                          0) == 0);
  CHECK(m.message().find("found version " + v) != std::string::npos);
}

TEST_CASE("every kept file of a version older than this build reads is refused, naming its version") {
  // Version 1 integrated the root's height; version 2 stores it above the ground (no migration exists).
  for (uint32_t v = 1; v < kOldestModelVersion; ++v) {
    CAPTURE(v);
    const std::string path = fixture_path(v);
    REQUIRE_MESSAGE(std::filesystem::exists(path), "keep the file of every past version: " << path);
    auto m = decode_model(read_bytes(path), "old.p2m");
    REQUIRE_FALSE(m);
    CHECK(m.message().find("model file version " + std::to_string(v) + " is older than this build reads") !=
          std::string::npos);
  }
}

TEST_CASE("a version-3 model file, from before schedules, reads as a constant learning rate") {
  std::vector<uint8_t> b = read_bytes(fixture_path(3));
  auto m = decode_model(b, "v3.p2m");
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m->train.learning_rate_schedule == LearningRateSchedule::kConstant);
  CHECK(m->train.schedule_steps == 0);
}
