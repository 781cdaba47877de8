// Tiny real training runs for the trainer tests: the MANN gallop clip (155 frames at 60 fps) as the source
// and the project's T.rex pose set as the target, batch 2 and 16-frame windows so a step takes milliseconds.
#pragma once

#include <doctest/doctest.h>

#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "clip_loading.h"
#include "engine/clip_io.h"
#include "retarget/trainer.h"

namespace p2m::test {

inline engine::Clip sample_clip(const std::string& rel) {
  auto c = engine::load_clip(source_path("samples/" + rel));
  REQUIRE_MESSAGE(c, c.message());
  return std::move(*c);
}

inline retarget::TrainerInputs tiny_inputs(retarget::Variant variant = retarget::Variant::kP2m) {
  retarget::TrainerInputs in;
  in.source_clips.push_back(load_shared_clip("dog/D1_010_KAN01_002.bvh"));
  in.target_poses.push_back(sample_clip("trex_poses.bvh"));
  in.model = retarget::ModelConfig::for_variant(variant);
  in.train.batch_size = 2;
  in.train.window = 16;
  in.train.history_size = 3;  // small, so the pool fills and starts replacing within a few steps
  in.train.threads = 1;
  in.train.seed = 7;
  return in;
}

inline std::unique_ptr<retarget::Trainer> make_trainer(retarget::TrainerInputs in) {
  auto t = retarget::Trainer::create(std::move(in));
  REQUIRE_MESSAGE(t, t.message());
  return std::move(*t);
}

// N steps of a trainer, each required to succeed; the loss history after them.
inline std::vector<retarget::LossRecord> run_steps(retarget::Trainer& t, int n) {
  for (int i = 0; i < n; ++i) {
    const Status s = t.step();
    REQUIRE_MESSAGE(s, s.message());
  }
  return t.history();
}

// CTest runs every test case as its own process, two at a time: the process id keeps their files apart.
// The tiny run after one step, made once per test binary (every test that only reads it shares it).
inline retarget::Trainer& trained_tiny() {
  static std::unique_ptr<retarget::Trainer> t = [] {
    auto x = make_trainer(tiny_inputs());
    REQUIRE(x->step());
    return x;
  }();
  return *t;
}

inline std::string temp_path(const std::string& name) {
  return binary("") + "../" + std::to_string(::getpid()) + "_" + name;
}

}  // namespace p2m::test
