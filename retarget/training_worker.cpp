// The training worker: steps a Trainer on its own thread, obeys pause/stop between steps, writes
// checkpoints and publishes immutable snapshots (at most every 50 ms, and at every change of state).
#include <chrono>

#include "retarget/nn/parallel.h"
#include "retarget/trainer.h"

namespace p2m::retarget {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

TrainingWorker::TrainingWorker(std::unique_ptr<Trainer> trainer, WorkerOptions options)
    : trainer_(std::move(trainer)), options_(std::move(options)) {
  if (!options_.preview_input && trainer_ && !trainer_->source_clips().empty()) {
    const auto& clips = trainer_->source_clips();
    const int k = options_.preview_clip >= 0 && options_.preview_clip < static_cast<int>(clips.size()) ? options_.preview_clip : 0;
    options_.preview_input = std::make_shared<const engine::Clip>(clips[k]);
  }
  auto s = std::make_shared<TrainingSnapshot>();
  s->step = trainer_ ? trainer_->step_count() : 0;
  s->total_steps = options_.total_steps;
  if (trainer_) s->history = trainer_->history();
  s->preview_source = options_.preview_input;
  latest_ = s;
}

TrainingWorker::~TrainingWorker() {
  request_stop();
  join();
}

void TrainingWorker::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable() || !trainer_) return;
  start_time_s_ = now_s();
  thread_ = std::thread([this] { run(); });
}

void TrainingWorker::pause() {
  std::lock_guard<std::mutex> lock(mutex_);
  pause_requested_ = true;
}

void TrainingWorker::resume() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pause_requested_ = false;
  }
  wake_.notify_all();
}

void TrainingWorker::request_stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  wake_.notify_all();
}

void TrainingWorker::join() {
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<const TrainingSnapshot> TrainingWorker::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::unique_ptr<Trainer> TrainingWorker::take_trainer() {
  join();
  return std::move(trainer_);
}

// Called on the worker thread only: the trainer is not shared while it runs.
void TrainingWorker::publish(TrainingState state, const std::string& message, bool make_preview) {
  auto s = std::make_shared<TrainingSnapshot>();
  const auto previous = latest();
  s->step = trainer_->step_count();
  s->total_steps = options_.total_steps;
  s->state = state;
  s->message = message;
  s->elapsed_s = now_s() - start_time_s_;
  const int done = s->step - first_step_;
  s->steps_per_s = s->elapsed_s > 0 ? done / s->elapsed_s : 0;
  s->history = trainer_->history();
  s->preview = previous->preview;
  s->preview_step = previous->preview_step;
  s->preview_source = options_.preview_input;
  s->checkpoint_message = checkpoint_message_;
  if (make_preview && options_.preview_input) {
    auto clip = trainer_->model().retarget(*options_.preview_input);
    if (clip) {
      s->preview = std::make_shared<const engine::Clip>(std::move(*clip));
      s->preview_step = s->step;
    } else if (s->message.empty()) {
      s->message = "preview failed: " + clip.message();
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = std::move(s);
}

void TrainingWorker::run() {
  // A GUI drawing a frame holds the cores (nn::ComputeHold); the training steps between its frames.
  nn::set_thread_yields_to_holds(true);
  first_step_ = trainer_->step_count();
  double last_publish = 0;
  publish(TrainingState::kRunning, "", options_.preview_every > 0);
  for (;;) {
    bool paused_now = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (pause_requested_ && !stop_requested_) paused_now = true;
    }
    if (paused_now) {
      publish(TrainingState::kPaused, "", false);
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return !pause_requested_ || stop_requested_; });
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_requested_) break;
    }
    if (trainer_->step_count() >= options_.total_steps) {
      if (!options_.checkpoint_path.empty()) checkpoint();
      publish(TrainingState::kFinished, "", options_.preview_every > 0);
      return;
    }
    if (auto st = trainer_->step(); !st) {
      publish(TrainingState::kFailed, st.message() + (options_.checkpoint_path.empty() ? "" : "; the last good checkpoint is kept"), false);
      return;
    }
    const int step = trainer_->step_count();
    if (options_.checkpoint_every > 0 && !options_.checkpoint_path.empty() && step % options_.checkpoint_every == 0)
      checkpoint();
    const bool preview = options_.preview_every > 0 && step % options_.preview_every == 0;
    if (preview || now_s() - last_publish >= 0.05) {
      publish(TrainingState::kRunning, "", preview);
      last_publish = now_s();
    }
  }
  if (!options_.checkpoint_path.empty()) checkpoint();
  publish(TrainingState::kStopped, "", false);
}

void TrainingWorker::checkpoint() {
  const Status s = trainer_->save(options_.checkpoint_path);
  checkpoint_message_ = s ? "saved step " + std::to_string(trainer_->step_count()) + " to " + options_.checkpoint_path
                          : "checkpoint failed: " + s.message();
}

}  // namespace p2m::retarget
