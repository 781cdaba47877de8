// The studio's side of a training run: builds the Trainer on a helper thread, runs it on a
// retarget::TrainingWorker, and turns its snapshots into what the panels show. Every call is
// made from the GUI thread and returns at once; only shutdown() waits for the worker.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/clip.h"
#include "engine/status.h"

namespace p2m::studio {

// Edits of the automatic pairing, kept as names so they survive reloading a file.
struct PairingEdits {
  std::vector<std::string> source_drop, target_drop;  // joints whose subtree is dropped
  // Role name ("hind-left", "tail", ...) -> the joint its chain ends at (retarget::SideOptions::ee_map).
  std::vector<std::pair<std::string, std::string>> source_ee, target_ee;
  bool operator==(const PairingEdits&) const = default;
};

struct TrainingRequest {
  std::vector<engine::Clip> source_clips;
  std::vector<engine::Clip> target_poses;
  PairingEdits pairing;
  std::string variant = "p2m";  // p2m | frame-level | no-gan
  int steps = 1000;
  int threads = 1;              // compute threads of the worker (the GUI thread is extra)
  int preview_every = 25;
  int batch_size = 0;           // 0: the trainer's default
  int window = 0;               // frames per training window; 0: the trainer's default
  std::shared_ptr<const engine::Clip> preview_input;  // the source clip to retarget for the preview
};

// Loss terms as plotted: names and one series per term, one value per recorded step.
struct LossHistory {
  std::vector<std::string> names;
  std::vector<int> steps;
  std::vector<std::vector<float>> values;  // [term][record]
};

enum class SessionState { kIdle, kPreparing, kRunning, kPaused, kStopping, kFinished, kStopped, kFailed, kModelLoaded };
const char* session_state_name(SessionState s);

class TrainingSession {
 public:
  TrainingSession();
  ~TrainingSession();  // shutdown()
  TrainingSession(const TrainingSession&) = delete;
  TrainingSession& operator=(const TrainingSession&) = delete;


  Status start(TrainingRequest request);  // fails at once on a bad request; otherwise prepares in the background
  void pause();
  void resume();
  void stop();  // asks the worker to stop; poll() collects it once it has
  // Reads the worker's latest snapshot; call once per frame. Returns true when the preview changed.
  bool poll();
  // Requests stop and joins every thread (the app's shutdown path, and tests).
  void shutdown();

  Status save_model(const std::string& path) const;  // when a trainer is held (after a run, or a loaded model)
  Status load_model(const std::string& path);
  // Retargets with the held trainer (a loaded model or a finished run).
  Result<engine::Clip> retarget(const engine::Clip& source) const;

  SessionState state() const { return state_; }
  bool busy() const;           // preparing, running, paused or stopping
  bool has_trainer() const;    // save/retarget possible
  int step() const { return step_; }
  int total_steps() const { return total_steps_; }
  double steps_per_s() const { return steps_per_s_; }
  double elapsed_s() const { return elapsed_s_; }
  const std::string& message() const { return message_; }
  const LossHistory& losses() const { return losses_; }
  std::shared_ptr<const engine::Clip> preview() const { return preview_; }
  int preview_step() const { return preview_step_; }
  std::string pairing_description() const { return pairing_description_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SessionState state_ = SessionState::kIdle;
  int step_ = 0, total_steps_ = 0, preview_step_ = -1;
  double steps_per_s_ = 0, elapsed_s_ = 0;
  std::string message_, pairing_description_;
  LossHistory losses_;
  std::shared_ptr<const engine::Clip> preview_;
};

}  // namespace p2m::studio
