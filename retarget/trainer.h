// The trainer: a synchronous step() over a dataset built from source clips and target poses, and
// a worker thread that runs it and publishes immutable snapshots for the GUI and the CLI.
// Threads share only `std::shared_ptr<const TrainingSnapshot>` and the pause/stop requests.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/clip.h"
#include "engine/status.h"
#include "retarget/config.h"
#include "retarget/iteration.h"
#include "retarget/model.h"
#include "retarget/nn/precision.h"
#include "retarget/pairing.h"

namespace p2m::retarget {

struct TrainerInputs {
  std::vector<engine::Clip> source_clips;   // motion of the source creature
  std::vector<engine::Clip> target_poses;   // unordered pose sources of the target creature
  PairingOptions pairing;
  ModelConfig model;
  TrainConfig train;
  // A step whose generator or critic loss exceeds this in magnitude counts as divergence.
  double divergence_limit = 1e6;
  // The products of the convolutions and critics in training steps (nn/precision.h): auto is bf16
  // where the CPU has AVX-512 BF16. Not part of the model file (weights stay fp32 either way); bf16 on
  // a CPU without it fails create() and resume().
  nn::MatmulPrecision precision = nn::MatmulPrecision::kAuto;
};

enum class TrainingState { kIdle, kRunning, kPaused, kStopped, kFinished, kFailed };
const char* training_state_name(TrainingState s);

// Everything a viewer needs about a run at one moment; never modified after publication.
struct TrainingSnapshot {
  int step = 0;                       // iterations completed
  int total_steps = 0;                // the run's budget
  TrainingState state = TrainingState::kIdle;
  std::string message;                // why it stopped (error text on kFailed)
  double steps_per_s = 0;
  double elapsed_s = 0;
  std::vector<LossRecord> history;    // every step so far (the GUI plots it)
  // A retarget of the chosen preview clip by the current G (null until the first preview).
  std::shared_ptr<const engine::Clip> preview;
  std::shared_ptr<const engine::Clip> preview_source;  // the source clip the preview retargets
  int preview_step = -1;              // the step the preview was made at
  std::string checkpoint_message;     // the last checkpoint written (or why it failed)
};

class Trainer {
 public:
  // Pairs the skeletons, builds features, statistics, windows and the networks. Errors name the
  // file and the problem (no usable poses, NaN, no pairing: which chains differ).
  static Result<std::unique_ptr<Trainer>> create(TrainerInputs inputs);
  // A trained model for retargeting and evaluation (no dataset). Checks magic, version, checksum.
  static Result<std::unique_ptr<Trainer>> load_model(const std::string& path);
  // Continues the run saved at `path` on the same inputs (their skeletons must be the model's).
  static Result<std::unique_ptr<Trainer>> resume(const std::string& path, TrainerInputs inputs);
  ~Trainer();

  // One iteration. Fails (and changes nothing observable) on NaN or divergence.
  Status step();
  int step_count() const;
  const LossRecord& last_losses() const;
  const std::vector<LossRecord>& history() const;
  const Pairing& pairing() const;
  const ModelConfig& model_config() const;
  const TrainConfig& train_config() const;
  nn::MatmulPrecision precision() const;  // resolved: kFp32 or kBf16
  bool can_train() const;  // false for a model loaded without its dataset

  // The inference half: what retarget and eval use (Model::retarget). The two below forward to it.
  const Model& model() const;
  Result<engine::Clip> retarget(const engine::Clip& source_clip, RetargetOptions options = {}) const;
  Result<RetargetDetail> retarget_detailed(const engine::Clip& source_clip, RetargetOptions options = {}) const;

  const engine::Skeleton& source_skeleton() const;  // the original skeletons
  const engine::Skeleton& target_skeleton() const;
  const std::vector<engine::Clip>& source_clips() const;  // empty for a loaded model
  // The target's training poses on its reduced skeleton (one motion per pose source), for precision/recall.
  std::vector<engine::Motion> target_pose_motions() const;
  // Every weight of the three networks, concatenated (tests compare runs with it).
  std::vector<float> weights() const;
  // Writes the model file (.p2m) through a temporary file renamed into place.
  Status save(const std::string& path) const;

  struct Impl;

 private:
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct WorkerOptions {
  int total_steps = 1000;
  int preview_every = 50;            // steps between preview retargets (0: never)
  int preview_clip = 0;              // index into the trainer's source clips... or use preview_input
  std::shared_ptr<const engine::Clip> preview_input;  // the clip to preview (a source clip)
  std::string checkpoint_path;       // empty: no checkpoints
  int checkpoint_every = 0;
};

// Owns a Trainer on its own thread. The GUI calls latest() each frame; it never blocks on training.
// The thread yields to nn::ComputeHold (a GUI holds the cores while it draws a frame).
class TrainingWorker {
 public:
  TrainingWorker(std::unique_ptr<Trainer> trainer, WorkerOptions options);
  ~TrainingWorker();  // requests stop and joins
  void start();
  void pause();
  void resume();
  void request_stop();
  void join();
  std::shared_ptr<const TrainingSnapshot> latest() const;
  // After join(): hands the trainer back (e.g. to save or retarget).
  std::unique_ptr<Trainer> take_trainer();

 private:
  void run();
  void publish(TrainingState state, const std::string& message, bool make_preview);
  void checkpoint();  // worker thread only
  std::unique_ptr<Trainer> trainer_;
  WorkerOptions options_;
  std::thread thread_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool pause_requested_ = false, stop_requested_ = false;
  std::shared_ptr<const TrainingSnapshot> latest_;
  double start_time_s_ = 0;
  int first_step_ = 0;              // the trainer's step when run() began (steps/s counts from it)
  std::string checkpoint_message_;  // worker thread only
};

}  // namespace p2m::retarget
