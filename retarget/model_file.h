// The .p2m model file: everything a trained (or half-trained) run needs to retarget, evaluate and resume
// bit-identically, behind a magic, a version and an FNV-1a checksum; written to a temporary file and
// renamed into place.
//
// Layout (little-endian): "P2M\0MODL", u32 version, then the sections below in order, then u64 FNV-1a of
// every byte before it. Strings and arrays are u32-length-prefixed; floats are IEEE binary32, doubles
// binary64.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/skeleton.h"
#include "engine/status.h"
#include "retarget/config.h"
#include "retarget/features.h"
#include "retarget/pairing.h"
#include "retarget/iteration.h"

namespace p2m::retarget {

constexpr char kModelMagic[8] = {'P', '2', 'M', '\0', 'M', 'O', 'D', 'L'};
// The version this build writes, and the oldest it still reads. Changing the layout bumps
// kModelVersion; decode_model keeps reading every version from kOldestModelVersion on (branching on
// the version where a section changed, filling what an old file lacks with what that version
// implied), and tests/data/models/ keeps one small file of each version that tests load. A version
// outside the range is refused with a message naming it and what to do.
// 2: the ground heights and body frames; the velocity slot's up channel holds the root's height above
// the ground. Version 1 files cannot be migrated (their root height is an integrated velocity the
// networks were trained on), so they are refused with what to do.
// 3: the root loss (LossWeights::root) and its history term; a version-2 file reads both as 0 (it was
// trained without the term).
// 4: the learning rate's schedule (TrainConfig::learning_rate_schedule, schedule_steps); a version-3 file
// reads as constant (every run kept its rate).
constexpr uint32_t kModelVersion = 4;
constexpr uint32_t kOldestModelVersion = 2;

// One ParamStore with its Adam state, as stored: names and shapes check the rebuilt networks.
struct StoredParams {
  std::vector<std::string> names;
  std::vector<std::vector<int>> shapes;
  std::vector<float> values;
  int64_t adam_steps = 0;
  std::vector<float> adam_m, adam_v;  // empty before the first Adam step
};

struct ModelFile {
  ModelConfig model;
  TrainConfig train;
  PairingOptions pairing_options;
  engine::Skeleton source_skeleton, target_skeleton;  // the originals, as read from the files
  Pairing pairing;                                    // stored: the weights belong to these reduced skeletons
  NormStats source_stats, target_stats;
  ConstantJoints target_constant;                     // fixed at the generator output (un-normalized 6D)
  std::vector<ClipFeatures> target_poses;             // un-normalized reduced target poses (for eval)
  engine::Vec3 target_root_rest;                      // the target poses' mean root position
  // Up coordinate of each side's ground: where its own clips / poses put their feet (ground_height).
  double source_ground = 0, target_ground = 0;
  // Each side's body frame (features.h body_frame) from its reference pose.
  engine::Quat source_frame{}, target_frame{};
  StoredParams generator, pose, motion;
  int step = 0;
  std::vector<LossRecord> history;
  std::vector<std::vector<float>> pool_pose, pool_motion;  // history pool windows, in pool order
};

// Serialises and writes atomically (engine/atomic_file.h); a failure leaves no file.
Status write_model_file(const std::string& path, const ModelFile& file);
// Reads and checks magic, size, version, checksum and every field; messages name `path`.
Result<ModelFile> read_model_file(const std::string& path);

// The same on memory (tests corrupt bytes with these).
std::vector<uint8_t> encode_model(const ModelFile& file);
Result<ModelFile> decode_model(const std::vector<uint8_t>& bytes, const std::string& name);

}  // namespace p2m::retarget
