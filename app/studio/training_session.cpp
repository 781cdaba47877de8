// TrainingSession over retarget::Trainer and TrainingWorker. The trainer is created on a helper
// thread (building features and networks takes a while) so the GUI never waits; afterwards the
// worker owns it until the run ends and hands it back for saving and exporting.
#include "app/studio/training_session.h"

#include "app/studio/pairing_info.h"

#include <chrono>
#include <future>

#include "retarget/trainer.h"

namespace p2m::studio {

const char* session_state_name(SessionState s) {
  switch (s) {
    case SessionState::kIdle: return "idle";
    case SessionState::kPreparing: return "preparing";
    case SessionState::kRunning: return "running";
    case SessionState::kPaused: return "paused";
    case SessionState::kStopping: return "stopping";
    case SessionState::kFinished: return "finished";
    case SessionState::kStopped: return "stopped";
    case SessionState::kFailed: return "failed";
    case SessionState::kModelLoaded: return "model loaded";
  }
  return "?";
}

bool TrainingSession::busy() const {
  return state_ == SessionState::kPreparing || state_ == SessionState::kRunning || state_ == SessionState::kPaused ||
         state_ == SessionState::kStopping;
}

using retarget::Trainer;
using retarget::TrainingState;
using retarget::TrainingWorker;

namespace {

// The loss terms the panel plots: retarget::kLossTerms, in its order.
constexpr int kTerms = retarget::kLossTermCount;

void terms_of(const retarget::IterationLosses& l, float out[kTerms]) {
  for (int i = 0; i < kTerms; ++i) out[i] = l.*retarget::kLossTerms[i].field;
}

}  // namespace

struct TrainingSession::Impl {
  std::future<Result<std::unique_ptr<Trainer>>> preparing;
  std::unique_ptr<TrainingWorker> worker;
  std::unique_ptr<Trainer> trainer;  // held when no worker runs
  std::shared_ptr<const retarget::TrainingSnapshot> seen;
  retarget::WorkerOptions worker_options;
  bool stop_while_preparing = false;
};

TrainingSession::TrainingSession() : impl_(std::make_unique<Impl>()) {
  for (const retarget::LossTerm& term : retarget::kLossTerms) losses_.names.emplace_back(term.label);
  losses_.values.resize(kTerms);
}
TrainingSession::~TrainingSession() { shutdown(); }

Status TrainingSession::start(TrainingRequest request) {
  if (busy()) return Status::error(format_error("training", 0, "a run is already active", "stop it first"));
  if (request.source_clips.empty() || request.target_poses.empty())
    return Status::error(format_error("training", 0, "cannot start", "a source clip and a target pose set", "missing files"));
  retarget::TrainerInputs inputs;
  if (!retarget::variant_from_name(request.variant, &inputs.model.variant))
    return Status::error(format_error("training", 0, "unknown variant", retarget::variant_choices(), "'" + request.variant + "'"));
  inputs.model = retarget::ModelConfig::for_variant(inputs.model.variant);
  inputs.train.threads = std::max(1, request.threads);
  if (request.batch_size > 0) inputs.train.batch_size = request.batch_size;
  if (request.window > 0) inputs.train.window = request.window;
  inputs.source_clips = std::move(request.source_clips);
  inputs.target_poses = std::move(request.target_poses);
  inputs.pairing = pairing_options(request.pairing);

  impl_->worker.reset();
  impl_->trainer.reset();
  impl_->seen.reset();
  impl_->stop_while_preparing = false;
  impl_->worker_options = {};
  impl_->worker_options.total_steps = std::max(1, request.steps);
  impl_->worker_options.preview_every = std::max(1, request.preview_every);
  impl_->worker_options.preview_input = request.preview_input;
  impl_->preparing = std::async(std::launch::async, [in = std::move(inputs)]() mutable { return Trainer::create(std::move(in)); });

  state_ = SessionState::kPreparing;
  step_ = 0;
  total_steps_ = impl_->worker_options.total_steps;
  steps_per_s_ = elapsed_s_ = 0;
  message_.clear();
  pairing_description_.clear();
  preview_.reset();
  preview_step_ = -1;
  losses_.steps.clear();
  for (auto& v : losses_.values) v.clear();
  return Status::ok();
}

void TrainingSession::pause() {
  if (state_ == SessionState::kRunning && impl_->worker) {
    impl_->worker->pause();
    state_ = SessionState::kPaused;
  }
}

void TrainingSession::resume() {
  if (state_ == SessionState::kPaused && impl_->worker) {
    impl_->worker->resume();
    state_ = SessionState::kRunning;
  }
}

void TrainingSession::stop() {
  if (state_ == SessionState::kPreparing) {
    impl_->stop_while_preparing = true;
    state_ = SessionState::kStopping;
  } else if ((state_ == SessionState::kRunning || state_ == SessionState::kPaused) && impl_->worker) {
    impl_->worker->request_stop();
    state_ = SessionState::kStopping;
  }
}

bool TrainingSession::poll() {
  Impl& m = *impl_;
  if (m.preparing.valid() && m.preparing.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    auto trainer = m.preparing.get();
    if (!trainer) {
      state_ = SessionState::kFailed;
      message_ = trainer.message();
      return false;
    }
    pairing_description_ = (*trainer)->pairing().description;
    if (m.stop_while_preparing) {
      m.trainer = std::move(*trainer);
      state_ = SessionState::kStopped;
      message_ = "stopped before the first step";
      return false;
    }
    m.worker = std::make_unique<TrainingWorker>(std::move(*trainer), m.worker_options);
    m.worker->start();
    state_ = SessionState::kRunning;
  }
  if (!m.worker) return false;
  std::shared_ptr<const retarget::TrainingSnapshot> snap = m.worker->latest();
  if (!snap || snap == m.seen) return false;
  m.seen = snap;
  step_ = snap->step;
  total_steps_ = snap->total_steps;
  steps_per_s_ = snap->steps_per_s;
  elapsed_s_ = snap->elapsed_s;
  // History only grows: append what this snapshot adds.
  for (const retarget::LossRecord& r : snap->history) {
    if (!losses_.steps.empty() && r.step <= losses_.steps.back()) continue;
    float v[kTerms];
    terms_of(r.losses, v);
    losses_.steps.push_back(r.step);
    for (int i = 0; i < kTerms; ++i) losses_.values[i].push_back(v[i]);
  }
  bool preview_changed = false;
  if (snap->preview && snap->preview_step != preview_step_) {
    preview_ = snap->preview;
    preview_step_ = snap->preview_step;
    preview_changed = true;
  }
  const TrainingState s = snap->state;
  if (s == TrainingState::kFinished || s == TrainingState::kStopped || s == TrainingState::kFailed) {
    // The worker has left its loop: joining returns at once.
    m.worker->join();
    m.trainer = m.worker->take_trainer();
    m.worker.reset();
    state_ = s == TrainingState::kFinished ? SessionState::kFinished
             : s == TrainingState::kStopped ? SessionState::kStopped : SessionState::kFailed;
    message_ = snap->message;
  } else if (state_ != SessionState::kStopping) {
    state_ = s == TrainingState::kPaused ? SessionState::kPaused : SessionState::kRunning;
  }
  return preview_changed;
}

void TrainingSession::shutdown() {
  if (!impl_) return;
  Impl& m = *impl_;
  if (m.worker) {
    m.worker->request_stop();
    m.worker->join();
    m.trainer = m.worker->take_trainer();
    m.worker.reset();
    if (busy()) state_ = SessionState::kStopped;
  }
  if (m.preparing.valid()) {
    auto t = m.preparing.get();  // the helper finishes its build; nothing else waits on it
    if (t) m.trainer = std::move(*t);
    if (busy()) state_ = SessionState::kStopped;
  }
}

bool TrainingSession::has_trainer() const { return impl_->trainer != nullptr; }

Status TrainingSession::save_model(const std::string& path) const {
  if (!impl_->trainer)
    return Status::error(format_error(path, 0, "no model to save", "a finished or stopped run, or a loaded model",
                                      busy() ? "a run still active (stop it first)" : "none"));
  return impl_->trainer->save(path);
}

Status TrainingSession::load_model(const std::string& path) {
  if (busy()) return Status::error(format_error(path, 0, "cannot load a model now", "no active run", "a run in progress"));
  auto trainer = Trainer::load_model(path);
  if (!trainer) return trainer.status();
  impl_->trainer = std::move(*trainer);
  state_ = SessionState::kModelLoaded;
  step_ = impl_->trainer->step_count();
  total_steps_ = step_;
  message_ = "loaded " + path;
  pairing_description_ = impl_->trainer->pairing().description;
  losses_.steps.clear();
  for (auto& v : losses_.values) v.clear();
  for (const retarget::LossRecord& r : impl_->trainer->history()) {
    float v[kTerms];
    terms_of(r.losses, v);
    losses_.steps.push_back(r.step);
    for (int i = 0; i < kTerms; ++i) losses_.values[i].push_back(v[i]);
  }
  return Status::ok();
}

Result<engine::Clip> TrainingSession::retarget(const engine::Clip& source) const {
  if (!impl_->trainer) return Status::error(format_error("retarget", 0, "no model", "a finished run or a loaded model", "none"));
  return impl_->trainer->model().retarget(source);  // the Model, with its cleanup, as p2m retarget writes
}

}  // namespace p2m::studio
