// Studio actions: loading, pairing, training and export, each reporting to the log.
#include "app/studio/studio.h"

#include <algorithm>
#include <thread>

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
  // One core stays with the GUI thread (and llvmpipe), so the UI keeps its frame rate.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores - 1);
}

bool Studio::open_source(const std::string& path) {
  auto doc = load_source_document(path);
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
  log.info("source: " + path + " (" + std::to_string(source->view.clip->skeleton.joint_count()) + " joints, " +
           std::to_string(m.frame_count()) + " frames)");
  repair();
  return true;
}

bool Studio::open_target(const std::string& path) {
  auto doc = load_target_document(path);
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
  int poses = 0;
  for (const engine::Clip& c : target->poses) poses += c.motion.frame_count();
  log.info("target: " + path + " (" + std::to_string(target->view.clip->skeleton.joint_count()) + " joints, " +
           std::to_string(poses) + " poses)");
  repair();
  return true;
}

bool Studio::open_dropped(const std::string& path, float x_frac) {
  return x_frac < 0.5f ? open_source(path) : open_target(path);
}

void Studio::set_pairing_edits(const PairingEdits& edits) {
  if (edits == pairing_edits) return;
  pairing_edits = edits;
  settings.source_drop = edits.source_drop;
  settings.target_drop = edits.target_drop;
  settings.source_ee = ee_to_settings(edits.source_ee);
  settings.target_ee = ee_to_settings(edits.target_ee);
  repair();
}

void Studio::repair() {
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
    auto v = make_clip_view(training.preview());
    if (v) {
      preview = std::move(*v);
      rebuild_strips();
    } else {
      log.warning("preview: " + v.message());
    }
  }
}

void Studio::shutdown() { training.shutdown(); }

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
  if (Status s = engine::save_clip(path, *clip); !s) {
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
