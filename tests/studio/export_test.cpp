// The studio's Export: after a short run on the Fox, a .glb export is the Fox's own asset with the
// preview added as an animation named after the source clip; a .bvh export stays a skeleton; a
// BVH target exports as a proxy character.
#include <doctest/doctest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "app/studio/studio.h"
#include "engine/gltf_reader.h"
#include "tests/test_paths.h"

using namespace p2m::studio;

namespace {

Settings tiny_run() {
  Settings s;
  s.train_steps = 2;
  s.compute_threads = 1;
  s.batch_size = 2;
  s.window = 16;
  s.preview_every = 2;
  return s;
}

bool train_to_end(Studio& s) {
  if (!s.start_training()) return false;
  const auto start = std::chrono::steady_clock::now();
  // The preview is made from the last snapshot by a job of its own, which can still be running once the
  // training has ended (more likely on a loaded machine): wait for both.
  while (s.training.busy() || s.preview_pending()) {
    s.update(1.0 / 60.0);
    std::this_thread::yield();
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > 600) return false;
  }
  return s.preview.has_value();
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("studio_export_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

TEST_CASE("export .glb onto the Fox asset: its animations, the mesh's skeleton, and ours named after the source") {
  Studio s{tiny_run()};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::shared_data("gltf/Fox.glb")));
  REQUIRE(train_to_end(s));
  const std::string glb = temp("fox.glb");
  REQUIRE(s.export_retargeted(glb));
  auto back = p2m::engine::read_gltf_file(glb);
  REQUIRE_MESSAGE(back, back.message());
  std::vector<std::string> names;
  for (const auto& c : back->animations) names.push_back(c.name);
  CHECK(names == std::vector<std::string>{s.source->view.clip->name, "Survey", "Walk", "Run"});
  CHECK(back->animations.front().motion.frame_count() == s.preview->clip->motion.frame_count());
  const std::string bvh = temp("fox.bvh");
  CHECK(s.export_retargeted(bvh));
  CHECK(std::filesystem::file_size(bvh) > 100);
  std::filesystem::remove(glb);
  std::filesystem::remove(bvh);
}

TEST_CASE("export .glb of a BVH target: a proxy character, and a bad path is one logged error") {
  Studio s{tiny_run()};
  REQUIRE(s.open_source(p2m::test::shared_data("dog/D1_010_KAN01_002.bvh")));
  REQUIRE(s.open_target(p2m::test::source_path("samples/trex_poses.bvh")));
  REQUIRE(train_to_end(s));
  const std::string glb = temp("trex.glb");
  REQUIRE(s.export_retargeted(glb));
  auto back = p2m::engine::read_gltf_file(glb);
  REQUIRE_MESSAGE(back, back.message());
  CHECK(back->skeleton.joint_count() == s.preview->clip->skeleton.joint_count());
  REQUIRE(back->animations.size() == 1);
  std::filesystem::remove(glb);
  CHECK_FALSE(s.export_retargeted(temp("no_such_dir") + "/x.glb"));
}
