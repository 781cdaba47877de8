// The .p2m model file: a saved model loads and retargets exactly like the trainer that wrote it, and every
// kind of bad file fails with one clear message (truncated, corrupted, other version, not a model).
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "retarget/model_file.h"
#include "trainer_fixture.h"

using namespace p2m;
using namespace p2m::retarget;

namespace {

std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

// One trained model, saved once for every test of this file.
const std::vector<uint8_t>& saved_model() {
  static const std::vector<uint8_t> bytes = [] {
    auto t = test::make_trainer(test::tiny_inputs());
    for (int i = 0; i < 2; ++i) REQUIRE(t->step());
    const std::string path = test::temp_path("trainer_model_file_test.p2m");
    REQUIRE(t->save(path));
    auto b = read_bytes(path);
    std::remove(path.c_str());
    REQUIRE(b.size() > 64);  // the tests below patch bytes at fixed places
    return b;
  }();
  return bytes;
}

Result<ModelFile> decode(const std::vector<uint8_t>& b) { return decode_model(b, "model.p2m"); }

}  // namespace

TEST_CASE("a saved model loads and retargets bit-identically to its trainer") {
  auto t = test::make_trainer(test::tiny_inputs());
  REQUIRE(t->step());
  const std::string path = test::temp_path("trainer_model_load_test.p2m");
  REQUIRE(t->save(path));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    CHECK(e.path().filename().string().find("trainer_model_load_test.p2m.tmp") == std::string::npos);
  auto loaded = Trainer::load_model(path);
  REQUIRE_MESSAGE(loaded, loaded.message());
  CHECK_FALSE((*loaded)->can_train());
  CHECK((*loaded)->step_count() == 1);
  CHECK((*loaded)->weights() == t->weights());
  const engine::Clip clip = test::load_shared_clip("dog/D1_010_KAN01_002.bvh");
  auto a = t->retarget(clip);
  auto b = (*loaded)->retarget(clip);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(a->motion.frame_count() == b->motion.frame_count());
  CHECK(std::memcmp(a->motion.desc().local_rotations.data(), b->motion.desc().local_rotations.data(),
                    sizeof(engine::Quat) * a->motion.desc().local_rotations.size()) == 0);
  CHECK_FALSE((*loaded)->step());  // no dataset: says so instead of training
  std::remove(path.c_str());
}

TEST_CASE("the model file round-trips every field it stores") {
  auto m = decode(saved_model());
  REQUIRE_MESSAGE(m, m.message());
  CHECK(m->step == 2);
  CHECK(m->history.size() == 2);
  CHECK(m->train.batch_size == 2);
  CHECK(m->train.window == 16);
  CHECK(m->train.seed == 7);
  CHECK(m->model.variant == Variant::kP2m);
  CHECK(m->source_skeleton.joint_count() == 27);  // 21 joints + 6 End Sites of the MANN dog
  CHECK(m->source_skeleton.name(0) == "Hips");
  CHECK(m->pairing.final_slots > 0);
  CHECK(m->pool_pose.size() == 3);  // 2 steps x batch 2, capped at the pool size 3
  CHECK(m->generator.adam_steps == 2);
  CHECK(m->generator.adam_m.size() == m->generator.values.size());
  CHECK(encode_model(*m) == saved_model());  // nothing lost or reordered
}

TEST_CASE("a truncated model file is reported as truncated") {
  std::vector<uint8_t> b = saved_model();
  b.resize(b.size() / 2);
  auto m = decode(b);
  REQUIRE_FALSE(m);
  CHECK(m.message().find("model.p2m: file ends early (truncated)") == 0);
  b.resize(10);
  CHECK(decode(b).message().find("truncated") != std::string::npos);
}

TEST_CASE("a corrupted byte in a model file is a checksum mismatch") {
  std::vector<uint8_t> b = saved_model();
  b[b.size() / 2] ^= 0x10;
  auto m = decode(b);
  REQUIRE_FALSE(m);
  CHECK(m.message().find("model.p2m: checksum mismatch") == 0);
}

TEST_CASE("a model file of another version names both versions") {
  std::vector<uint8_t> b = saved_model();
  const uint32_t v = 1;  // the format before the grounded root
  std::memcpy(b.data() + 8, &v, 4);
  auto m = decode(b);
  REQUIRE_FALSE(m);
  CHECK(m.message() ==
        "model.p2m: model file version 1 is older than this build reads: train the model again (p2m train), or open it "
        "with an older p2m; expected versions 2.." + std::to_string(kModelVersion) + ", found version 1");
}

TEST_CASE("a file that is not a model is refused by its magic") {
  std::vector<uint8_t> b = saved_model();
  b[0] = 'X';
  CHECK(decode(b).message().find("not a p2m model file") != std::string::npos);
  const std::string bvh = test::shared_data("dog/D1_010_KAN01_002.bvh");
  auto r = Trainer::load_model(bvh);
  REQUIRE_FALSE(r);
  CHECK(r.message().find("not a p2m model file") != std::string::npos);
  CHECK(Trainer::load_model(test::temp_path("no_such_model.p2m")).message().find("cannot open") != std::string::npos);
}

TEST_CASE("a bad field behind a valid checksum is still refused with its section named") {
  auto m = decode(saved_model());
  REQUIRE(m);
  ModelFile bad = *m;
  bad.generator.values.pop_back();  // the weights no longer fit the shapes
  auto r = decode(encode_model(bad));
  REQUIRE_FALSE(r);
  CHECK(r.message().find("generator weights") != std::string::npos);
  bad = *m;
  bad.source_stats.std[0] = 0;
  r = decode(encode_model(bad));
  REQUIRE_FALSE(r);
  CHECK(r.message().find("statistics") != std::string::npos);
}

TEST_CASE("a failed write leaves no model file behind") {
  auto t = test::make_trainer(test::tiny_inputs());
  const std::string path = test::temp_path("no_such_dir/model.p2m");
  const Status s = t->save(path);
  REQUIRE_FALSE(s);
  CHECK(s.message().find("cannot create a temporary file") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(path));
}
