// Studio actions: loading, pairing, training and export, each reporting to the log.
#include "app/studio/studio.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>
#include <utility>

#include "engine/clip_io.h"

namespace p2m::studio {

namespace {

std::vector<std::pair<std::string, std::string>> ee_from_settings(const std::vector<std::string>& v) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& s : v) {
    const size_t eq = s.find('=');
    if (eq != std::string::npos) out.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return out;
}

std::vector<std::string> ee_to_settings(const std::vector<std::pair<std::string, std::string>>& v) {
  std::vector<std::string> out;
  for (const auto& [role, joint] : v) out.push_back(role + "=" + joint);
  return out;
}

}  // namespace

Studio::Studio(Settings s) : settings(std::move(s)) {
  playback.loop = settings.loop;
  playback.speed = settings.speed;
  // The pairing chosen last time comes back with the files it was made for.
  pairing_edits.source_drop = settings.source_drop;
  pairing_edits.target_drop = settings.target_drop;
  pairing_edits.source_ee = ee_from_settings(settings.source_ee);
  pairing_edits.target_ee = ee_from_settings(settings.target_ee);
}

int Studio::threads_for_training() const {
  if (settings.compute_threads > 0) return settings.compute_threads;
  // Every core, like `p2m train`: the UI thread sleeps between frames and draws only what changed,
  // so a core kept for it would mostly idle (cores - 1 trained at 40 % of the CLI's rate on 2 cores).
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

bool Studio::open_source(const std::string& path) { return apply_source(load_source_document(path), path); }
bool Studio::open_target(const std::string& path) { return apply_target(load_target_document(path), path); }

void Studio::request_open(Side side, const std::string& path) {
  const auto kind = side == Side::kSource ? FileLoad::Kind::kSource : FileLoad::Kind::kTarget;
  loads_.push_back(std::make_unique<FileLoad>(kind, path));
  log.info(std::string("loading ") + (side == Side::kSource ? "source " : "target ") + path);
}

void Studio::open_dropped(const std::string& path, float x_frac) {
  request_open(x_frac < 0.5f ? Side::kSource : Side::kTarget, path);
}

void Studio::finish_loads() {
  for (const auto& l : loads_) l->wait();
  apply_finished_loads();
}

void Studio::apply_finished_loads() {
  for (size_t i = 0; i < loads_.size();) {
    FileLoad& l = *loads_[i];
    if (!l.ready()) {
      ++i;
      continue;
    }
    // A later request for the same side supersedes this one: its document is dropped unread.
    bool superseded = false;
    for (size_t k = i + 1; k < loads_.size(); ++k) superseded = superseded || loads_[k]->kind() == l.kind();
    if (!superseded) {
      const bool ok = l.kind() == FileLoad::Kind::kSource ? apply_source(l.take_source(), l.path())
                                                           : apply_target(l.take_target(), l.path());
      if (!ok) ++failed_loads_;
    }
    loads_.erase(loads_.begin() + static_cast<std::ptrdiff_t>(i));
  }
  if (train_when_loaded && loads_.empty()) {
    train_when_loaded = false;
    start_training();
  }
}

bool Studio::apply_source(Result<SourceDocument> doc, const std::string& path) {
  if (!doc) {
    log.error(doc.message());
    return false;
  }
  for (const std::string& w : doc.warnings) log.warning(w);
  source = std::move(*doc);
  const engine::Motion& m = source->view.clip->motion;
  playback.set_clip(m.frame_count(), m.fps());
  playback.play();
  settings.source_path = path;
  settings.add_recent(path);
  frame_camera[0] = true;
  preview.reset();
  ++preview_generation_;
  log.info("source: " + path + " (" + std::to_string(source->view.clip->skeleton.joint_count()) + " joints, " +
           std::to_string(m.frame_count()) + " frames)");
  recompute_pairing();
  return true;
}

bool Studio::apply_target(Result<TargetDocument> doc, const std::string& path) {
  if (!doc) {
    log.error(doc.message());
    return false;
  }
  for (const std::string& w : doc.warnings) log.warning(w);
  target = std::move(*doc);
  settings.target_path = path;
  settings.add_recent(path);
  frame_camera[1] = true;
  preview.reset();
  ++preview_generation_;
  int poses = 0;
  for (const engine::Clip& c : target->poses) poses += c.motion.frame_count();
  log.info("target: " + path + " (" + std::to_string(target->view.clip->skeleton.joint_count()) + " joints, " +
           std::to_string(poses) + " poses)");
  recompute_pairing();
  return true;
}

void Studio::set_pairing_edits(const PairingEdits& edits) {
  if (edits == pairing_edits) return;
  pairing_edits = edits;
  settings.source_drop = edits.source_drop;
  settings.target_drop = edits.target_drop;
  settings.source_ee = ee_to_settings(edits.source_ee);
  settings.target_ee = ee_to_settings(edits.target_ee);
  recompute_pairing();
}

void Studio::recompute_pairing() {
  pairing.reset();
  pairing_error.clear();
  if (source && target) {
    auto p = compute_pairing(*source->view.clip, target->poses, pairing_edits);
    if (p) {
      pairing = std::move(*p);
    } else {
      pairing_error = p.message();
      log.error(p.message());
    }
  }
  rebuild_strips();
}

void Studio::rebuild_strips() {
  strips = {};
  if (!source) return;
  strips = build_contact_strips(source->view, preview ? &*preview : nullptr, pairing ? &pairing->feet : nullptr);
}

bool Studio::start_training() {
  if (!source || !target) {
    log.error(format_error("training", 0, "cannot start", "a source clip and a target pose set", "missing files"));
    return false;
  }
  TrainingRequest r;
  r.source_clips = {*source->view.clip};
  r.target_poses = target->poses;
  r.pairing = pairing_edits;
  r.variant = settings.variant;
  r.steps = settings.train_steps;
  r.threads = threads_for_training();
  r.preview_every = settings.preview_every;
  r.batch_size = settings.batch_size;
  r.window = settings.window;
  r.preview_input = source->view.clip;
  if (Status s = training.start(std::move(r)); !s) {
    log.error(s.message());
    return false;
  }
  log.info("training: " + settings.variant + ", " + std::to_string(settings.train_steps) + " steps on " +
           std::to_string(threads_for_training()) + " compute thread(s)");
  return true;
}

void Studio::update(double dt_s) {
  apply_finished_loads();
  playback.advance(dt_s);
  settings.loop = playback.loop;
  settings.speed = playback.speed;
  const SessionState before = training.state();
  const bool preview_changed = training.poll();
  if (training.state() != before) {
    if (training.state() == SessionState::kFailed) log.error("training failed: " + training.message());
    else if (!training.busy()) log.info(std::string("training ") + session_state_name(training.state()) + " at step " + std::to_string(training.step()));
  }
  if (preview_changed && training.preview()) {
    if (preview_job_.valid()) preview_waiting_ = training.preview();
    else start_preview_job(training.preview());
  }
  poll_preview_job();
}

void Studio::start_preview_job(std::shared_ptr<const engine::Clip> clip) {
  preview_job_generation_ = preview_generation_;
  preview_job_ = std::async(std::launch::async, [c = std::move(clip)]() mutable { return make_clip_view(std::move(c)); });
}

void Studio::poll_preview_job() {
  if (!preview_job_.valid() || preview_job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  auto v = preview_job_.get();
  if (preview_job_generation_ != preview_generation_) {
    preview_waiting_.reset();  // made for files that have been replaced since
    return;
  }
  if (v) {
    preview = std::move(*v);
    rebuild_strips();
  } else {
    log.warning("preview: " + v.message());
  }
  if (preview_waiting_) start_preview_job(std::exchange(preview_waiting_, nullptr));
}

void Studio::shutdown() {
  training.shutdown();
  if (preview_job_.valid()) preview_job_.wait();
}

const ClipView* Studio::view(Side side) const {
  if (side == Side::kSource) return source ? &source->view : nullptr;
  if (preview) return &*preview;
  return target ? &target->view : nullptr;
}

bool Studio::export_retargeted(const std::string& path) {
  std::shared_ptr<const engine::Clip> clip = preview ? preview->clip : nullptr;
  if (!clip) {
    log.error(format_error(path, 0, "nothing to export", "a retargeted preview (train or load a model first)", "none"));
    return false;
  }
  // glTF output goes onto the target's own asset when it is one (its mesh, now moving), else onto a
  // proxy character; the animation takes the source clip's name, as `p2m retarget` names it.
  engine::SaveOptions options;
  const std::string ext = std::filesystem::path(target ? target->path : "").extension().string();
  if (ext == ".glb" || ext == ".gltf" || ext == ".GLB" || ext == ".GLTF") options.target_asset = target->path;
  if (source) options.animation_name = source->view.clip->name;
  if (Status s = engine::save_clip(path, *clip, options); !s) {
    log.error(s.message());
    return false;
  }
  settings.export_path = path;
  log.info("exported " + path);
  return true;
}

bool Studio::save_model(const std::string& path) {
  if (Status s = training.save_model(path); !s) {
    log.error(s.message());
    return false;
  }
  settings.model_path = path;
  log.info("saved model " + path);
  return true;
}

bool Studio::load_model(const std::string& path) {
  if (Status s = training.load_model(path); !s) {
    log.error(s.message());
    return false;
  }
  settings.model_path = path;
  log.info("loaded model " + path);
  if (source) {
    auto clip = training.retarget(*source->view.clip);
    if (!clip) {
      log.error(clip.message());
      return true;
    }
    auto v = make_clip_view(std::make_shared<const engine::Clip>(std::move(*clip)));
    if (v) {
      preview = std::move(*v);
      rebuild_strips();
    } else {
      log.error(v.message());
    }
  }
  return true;
}

}  // namespace p2m::studio
