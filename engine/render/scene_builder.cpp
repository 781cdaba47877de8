// Scene building: every size is a fraction of the skeleton's display height, so a hamster in
// centimetres and a T.rex in metres produce the same picture proportions.
#include "engine/render/scene_builder.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/kinematics.h"
#include "engine/skinning.h"

namespace p2m::render {

namespace {
// Sizes as fractions of a skeleton's height.
constexpr float kJointRadius = 0.022f;
constexpr float kRootRadius = 0.032f;
constexpr float kBoneRadiusParent = 0.02f;
constexpr float kBoneRadiusChildRatio = 0.45f;
constexpr float kBoneRadiusMaxOfLength = 0.3f;
constexpr float kFootprintRadius = 0.05f;
constexpr float kContactJointScale = 1.8f;
constexpr float kPastHalfWidth = 0.006f;
constexpr float kFutureHalfWidth = 0.011f;
constexpr float kStageMargin = 0.3f;
constexpr float kGapBetween = 0.5f;
constexpr float kGhostScale = 0.7f;
constexpr float kGhostFade = 0.6f;
constexpr int kMaxLayoutSamples = 240;
// A range whose X extent exceeds this many times its depth (and height) travels: lanes.
constexpr float kLaneRatio = 3.0f;

glm::vec3 to_display(engine::Vec3 p, engine::UpAxis up, float scale) {
  // Z-up data turns -90 degrees about X: (x, y, z) -> (x, z, -y), a proper rotation.
  const glm::vec3 v = up == engine::UpAxis::Z ? glm::vec3(p.x, p.z, -p.y) : glm::vec3(p.x, p.y, p.z);
  return v * scale;
}

glm::vec4 fade(glm::vec4 c, glm::vec4 towards, float t) { return glm::vec4(glm::mix(glm::vec3(c), glm::vec3(towards), t), 1); }

// Clips the ground segment a-b to the stage rectangle (Liang-Barsky); false when outside.
bool clip_to_stage(const Bounds& stage, glm::vec3& a, glm::vec3& b) {
  float t0 = 0, t1 = 1;
  const float dx = b.x - a.x, dz = b.z - a.z;
  const float p[4] = {-dx, dx, -dz, dz};
  const float q[4] = {a.x - stage.lo.x, stage.hi.x - a.x, a.z - stage.lo.z, stage.hi.z - a.z};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const float t = q[i] / p[i];
    if (p[i] < 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  }
  if (t0 > t1) return false;
  const glm::vec3 a0 = a;
  a = a0 + (b - a0) * t0;
  b = a0 + (b - a0) * t1;
  return true;
}

void add_ribbon(std::vector<FlatVertex>& out, glm::vec3 a, glm::vec3 b, float half_width, glm::vec4 colour) {
  const glm::vec3 d(b.x - a.x, 0, b.z - a.z);
  const float len = glm::length(d);
  if (len < 1e-9f) return;
  const glm::vec3 n = glm::vec3(-d.z, 0, d.x) * (half_width / len);
  for (glm::vec3 p : {a - n, b - n, b + n, a - n, b + n, a + n}) out.push_back({p, colour});
}

// 1, 2 or 5 times a power of ten, at least `x`.
float nice_step(float x) {
  const float p = std::pow(10.0f, std::floor(std::log10(std::max(x, 1e-6f))));
  for (float m : {1.0f, 2.0f, 5.0f, 10.0f})
    if (m * p >= x * 0.999f) return m * p;
  return 10 * p;
}

void add_pose(Scene& s, const ClipTrack& t, int frame, glm::vec3 offset, glm::vec4 colour, float size_scale) {
  const float h = t.height;
  for (int j = 0; j < t.joint_count; ++j) {
    const glm::vec3 p = t.position(frame, j) + offset;
    const float r = (t.parents[j] < 0 ? kRootRadius : kJointRadius) * h * size_scale;
    s.joints.push_back({p, r, colour});
    const int parent = t.parents[j];
    if (parent < 0) continue;
    const glm::vec3 q = t.position(frame, parent) + offset;
    const float len = glm::length(p - q);
    if (len < 1e-6f * h) continue;
    const float r0 = std::min(kBoneRadiusParent * h * size_scale, kBoneRadiusMaxOfLength * len);
    s.bones.push_back({q, r0, p, r0 * kBoneRadiusChildRatio, colour});
  }
}

void add_grid(Scene& s, const Bounds& stage, float max_height) {
  const glm::vec4 stage_colour(0.205f, 0.215f, 0.235f, 1), minor(0.27f, 0.28f, 0.31f, 1), major(0.37f, 0.38f, 0.42f, 1);
  const glm::vec3 a(stage.lo.x, 0, stage.lo.z), b(stage.hi.x, 0, stage.lo.z), c(stage.hi.x, 0, stage.hi.z),
      d(stage.lo.x, 0, stage.hi.z);
  for (glm::vec3 p : {a, b, c, a, c, d}) s.ground_triangles.push_back({p, stage_colour});
  const float step = nice_step(max_height / 4);
  for (int axis = 0; axis < 2; ++axis) {
    const float lo = axis == 0 ? stage.lo.x : stage.lo.z, hi = axis == 0 ? stage.hi.x : stage.hi.z;
    const float olo = axis == 0 ? stage.lo.z : stage.lo.x, ohi = axis == 0 ? stage.hi.z : stage.hi.x;
    for (long i = static_cast<long>(std::ceil(lo / step)); i * step <= hi; ++i) {
      const float v = static_cast<float>(i) * step;
      const glm::vec4 col = (i % 5 == 0) ? major : minor;
      const glm::vec3 p = axis == 0 ? glm::vec3(v, 0, olo) : glm::vec3(olo, 0, v);
      const glm::vec3 q = axis == 0 ? glm::vec3(v, 0, ohi) : glm::vec3(ohi, 0, v);
      s.ground_lines.push_back({p, col});
      s.ground_lines.push_back({q, col});
    }
  }
}

int window_frames(const ClipTrack& t, double window_s) { return std::max(0, static_cast<int>(std::lround(window_s * t.fps))); }

Bounds track_bounds(const ClipTrack& t, int first, int last, const SceneOptions& o) {
  Bounds b;
  const int w = window_frames(t, o.trajectory_window_s);
  const int pose_lo = o.ghost_every > 0 ? std::max(0, first - w) : first;
  const int pose_hi = o.ghost_every > 0 ? std::min(t.frame_count - 1, last + w) : last;
  const int stride = std::max(1, (pose_hi - pose_lo + 1) / kMaxLayoutSamples);
  for (int f = pose_lo; f <= pose_hi; f += stride)
    for (int j = 0; j < t.joint_count; ++j) b.add(t.position(f, j), kRootRadius * t.height);
  for (int j = 0; j < t.joint_count; ++j) b.add(t.position(pose_hi, j), kRootRadius * t.height);
  if (t.mesh && o.mesh) {
    for (int f = pose_lo; f <= pose_hi; f += stride) b.add(mesh_bounds(t, f));
    b.add(mesh_bounds(t, pose_hi));
  }
  b.lo.y = std::min(b.lo.y, 0.0f);
  return b;
}

Result<ClipTrack> fail(const engine::Clip& clip, const std::string& what, const std::string& expected, const std::string& found) {
  return Status::error(format_error(clip.source.empty() ? clip.name : clip.source, 0, what, expected, found));
}
}  // namespace

Result<ClipTrack> make_clip_track(const engine::Clip& clip, DisplayScale scale, std::optional<engine::UpAxis> known_up) {
  const engine::SkeletonAnalysis a = engine::analyze_skeleton(clip.skeleton, clip.motion, "clip", known_up ? known_up : clip.up);
  const std::vector<unsigned char> contacts = engine::foot_contacts(clip.skeleton, clip.motion, a.feet, a.height);
  return make_clip_track(clip, a, contacts, scale);
}

Result<ClipTrack> make_clip_track(const engine::Clip& clip, const engine::SkeletonAnalysis& analysis,
                                  const std::vector<unsigned char>& contacts, DisplayScale scale) {
  const engine::Skeleton& sk = clip.skeleton;
  const engine::Motion& mo = clip.motion;
  const int J = sk.joint_count(), F = mo.frame_count();
  if (J < 1 || F < 1 || mo.joint_count() != J)
    return fail(clip, "nothing to draw", "a skeleton with a motion of at least one frame",
                std::to_string(J) + " joints, " + std::to_string(F) + " frames");
  for (int f : analysis.feet)
    if (f < 0 || f >= J) return fail(clip, "bad foot index", "0.." + std::to_string(J - 1), std::to_string(f));
  if (!contacts.empty() && contacts.size() != static_cast<size_t>(F) * analysis.feet.size())
    return fail(clip, "contact labels do not match the clip", std::to_string(F * analysis.feet.size()) + " labels",
                std::to_string(contacts.size()));
  ClipTrack t;
  t.name = clip.name.empty() ? clip.source : clip.name;
  t.parents = sk.parents();
  t.joint_count = J;
  t.frame_count = F;
  t.fps = mo.fps();
  t.up = analysis.up;
  t.feet = analysis.feet;
  t.contacts = contacts.empty() ? std::vector<unsigned char>(static_cast<size_t>(F) * t.feet.size(), 0) : contacts;

  const std::vector<engine::Vec3> world = engine::clip_world_positions(sk, mo);
  t.positions.resize(world.size());
  for (size_t i = 0; i < world.size(); ++i) t.positions[i] = to_display(world[i], t.up, 1.0f);
  for (const glm::vec3& p : t.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return fail(clip, "non-finite joint position", "finite numbers", "NaN or Inf");
  // Stand the clip on y = 0: its lowest foot over the clip (any joint when it has no feet).
  float ground = 1e30f;
  for (int f = 0; f < F; ++f) {
    if (t.feet.empty())
      for (int j = 0; j < J; ++j) ground = std::min(ground, t.position(f, j).y);
    for (int j : t.feet) ground = std::min(ground, t.position(f, j).y);
  }
  // The display height is what the eye sees, the first pose's top above the ground (the
  // analysis' H sums chain lengths, which overstates crouched or long-necked creatures).
  float top = -1e30f;
  for (int j = 0; j < J; ++j) top = std::max(top, t.position(0, j).y);
  double height = top - ground;
  if (!(height > 1e-9)) height = analysis.height;
  if (!(height > 1e-9) || !std::isfinite(height)) height = analysis.rest_extent;
  if (!(height > 1e-9) || !std::isfinite(height)) height = 1;
  const double mpu = analysis.metres_per_unit > 0 ? analysis.metres_per_unit : 1.0;
  t.display_scale = static_cast<float>(scale == DisplayScale::kCommonHeight ? 1.0 / height : mpu);
  t.height = static_cast<float>(height) * t.display_scale;
  for (glm::vec3& p : t.positions) p = glm::vec3(p.x, p.y - ground, p.z) * t.display_scale;
  // The same map as a matrix, for meshes: up-axis turn, then the ground to 0, then the scale.
  glm::mat4 up_turn(1);
  if (t.up == engine::UpAxis::Z) {
    up_turn[1] = glm::vec4(0, 0, -1, 0);  // file +y -> display -z
    up_turn[2] = glm::vec4(0, 1, 0, 0);   // file +z -> display +y
  }
  t.display_from_file = glm::scale(glm::mat4(1), glm::vec3(t.display_scale)) *
                        glm::translate(glm::mat4(1), glm::vec3(0, -ground, 0)) * up_turn;
  const std::vector<engine::Vec3> path = engine::root_trajectory(mo, t.up);
  t.root_path.resize(F);
  for (int f = 0; f < F; ++f) {
    const glm::vec3 p = f < static_cast<int>(path.size()) ? to_display(path[f], t.up, t.display_scale) : t.position(f, 0);
    t.root_path[f] = {p.x, 0, p.z};
  }
  return t;
}

Status attach_mesh(ClipTrack& t, const engine::Clip& clip, std::shared_ptr<const engine::SkinnedMesh> mesh) {
  const std::string what = clip.source.empty() ? clip.name : clip.source;
  if (!mesh) return Status::error(format_error(what, 0, "no mesh to attach", "a mesh", "none"));
  if (Status s = engine::check_mesh_binding(*mesh, clip.skeleton, what); !s) return s;
  if (clip.motion.frame_count() != t.frame_count || clip.skeleton.joint_count() != t.joint_count)
    return Status::error(format_error(what, 0, "clip does not match its display track", std::to_string(t.frame_count) + " frames",
                                      std::to_string(clip.motion.frame_count())));
  const int J = t.joint_count;
  t.skin.resize(static_cast<size_t>(t.frame_count) * J);
  for (int f = 0; f < t.frame_count; ++f) {
    const std::vector<engine::AffineMap> m = engine::skin_transforms(*mesh, engine::world_pose(clip.skeleton, clip.motion, f));
    for (int j = 0; j < J; ++j) {
      glm::mat4 g(1);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) g[c][r] = static_cast<float>(m[j].linear[r][c]);
        g[3][r] = static_cast<float>(m[j].translation[r]);
      }
      t.skin[static_cast<size_t>(f) * J + j] = t.display_from_file * g;
    }
  }
  // Per joint, the bind-space box of the vertices it moves.
  t.mesh_boxes.assign(static_cast<size_t>(J), Bounds{});
  for (const engine::MeshPrimitive& p : mesh->primitives)
    for (int v = 0; v < p.vertex_count(); ++v)
      for (int i = 0; i < engine::kMaxInfluences; ++i) {
        const size_t k = static_cast<size_t>(v) * engine::kMaxInfluences + i;
        if (p.weights[k] > 0) t.mesh_boxes[p.joints[k]].add(glm::vec3(p.positions[v * 3], p.positions[v * 3 + 1], p.positions[v * 3 + 2]));
      }
  t.mesh = std::move(mesh);
  return Status::ok();
}

Bounds mesh_bounds(const ClipTrack& t, int frame) {
  Bounds b;
  if (!t.mesh) return b;
  const glm::mat4* m = t.skin_at(std::clamp(frame, 0, t.frame_count - 1));
  for (int j = 0; j < t.joint_count; ++j) {
    const Bounds& box = t.mesh_boxes[j];
    if (box.empty()) continue;
    for (int c = 0; c < 8; ++c) {
      const glm::vec3 corner((c & 1) ? box.hi.x : box.lo.x, (c & 2) ? box.hi.y : box.lo.y, (c & 4) ? box.hi.z : box.lo.z);
      b.add(glm::vec3(m[j] * glm::vec4(corner, 1)));
    }
  }
  return b;
}

float align_to_motion(const std::vector<ClipTrack*>& tracks) {
  if (tracks.empty() || !tracks[0] || tracks[0]->frame_count < 2) return 0;
  const ClipTrack& lead = *tracks[0];
  // The 2x2 covariance of the ground path (x, z).
  glm::dvec2 mean(0);
  for (const glm::vec3& p : lead.root_path) mean += glm::dvec2(p.x, p.z);
  mean /= static_cast<double>(lead.root_path.size());
  double sxx = 0, szz = 0, sxz = 0;
  for (const glm::vec3& p : lead.root_path) {
    const glm::dvec2 d = glm::dvec2(p.x, p.z) - mean;
    sxx += d.x * d.x, szz += d.y * d.y, sxz += d.x * d.y;
  }
  const double n = static_cast<double>(lead.root_path.size());
  sxx /= n, szz /= n, sxz /= n;
  const double mid = 0.5 * (sxx + szz), half_gap = std::sqrt(0.25 * (sxx - szz) * (sxx - szz) + sxz * sxz);
  const double major = mid + half_gap, minor = mid - half_gap;
  // Travel: twice the standard deviation along the major axis (a straight walk of length L has
  // L / sqrt(12) of it); "clear direction": major variance at least 4x the minor.
  if (2 * std::sqrt(major) < lead.height / 3 || major < 4 * std::max(minor, 0.0)) return 0;
  double angle = 0.5 * std::atan2(2 * sxz, sxx - szz);  // of the major axis, from +X towards +Z
  // Point it the way the clip goes, so the motion runs left to right.
  const glm::vec2 along(static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)));
  const glm::vec3 travel = lead.root_path.back() - lead.root_path.front();
  if (along.x * travel.x + along.y * travel.z < 0) angle += engine::kPi;
  // Rotating about +Y by `yaw` maps the direction at `angle` (x = cos, z = sin) onto +X.
  const float yaw = static_cast<float>(angle);
  if (std::abs(std::remainder(yaw, 2.0f * static_cast<float>(engine::kPi))) < 1e-3f) return 0;
  const glm::mat4 turn = glm::rotate(glm::mat4(1), yaw, glm::vec3(0, 1, 0));
  const glm::mat3 r(turn);
  for (ClipTrack* t : tracks) {
    if (!t) continue;
    for (glm::vec3& p : t->positions) p = r * p;
    for (glm::vec3& p : t->root_path) p = r * p;
    t->display_from_file = turn * t->display_from_file;
    for (glm::mat4& m : t->skin) m = turn * m;
  }
  return yaw;
}

Layout layout_side_by_side(const std::vector<TrackSpan>& spans, const SceneOptions& options) {
  Layout out;
  float max_height = 0;
  for (const TrackSpan& s : spans) max_height = std::max(max_height, s.track->height);
  std::vector<Bounds> raw;
  bool travelling = spans.size() > 1;
  for (const TrackSpan& s : spans) {
    const int first = std::clamp(s.first_frame, 0, s.track->frame_count - 1);
    const int last = std::clamp(s.last_frame, first, s.track->frame_count - 1);
    raw.push_back(track_bounds(*s.track, first, last, options));
    travelling = travelling && raw.back().size().x > kLaneRatio * std::max(raw.back().size().z, max_height);
  }
  // Clips that travel far along X (align_to_motion makes the travel run along X) walk in
  // parallel lanes, one behind the other, so the picture is one path long, not two; others
  // stand side by side along X.
  float cursor = 0;
  for (const Bounds& b : raw) {
    const glm::vec3 offset = travelling ? glm::vec3(-b.centre().x, 0, cursor - b.lo.z) : glm::vec3(cursor - b.lo.x, 0, -b.centre().z);
    cursor += (travelling ? b.size().z : b.size().x) + kGapBetween * max_height;
    out.offsets.push_back(offset);
  }
  const float extent = cursor - kGapBetween * max_height;
  const glm::vec3 centre_shift = travelling ? glm::vec3(0, 0, -extent * 0.5f) : glm::vec3(-extent * 0.5f, 0, 0);
  for (size_t i = 0; i < spans.size(); ++i) {
    out.offsets[i] += centre_shift;
    out.view.add(raw[i].lo + out.offsets[i]);
    out.view.add(raw[i].hi + out.offsets[i]);
  }
  if (out.view.empty()) return out;
  const float m = kStageMargin * max_height;
  out.stage.lo = {out.view.lo.x - m, 0, out.view.lo.z - m};
  out.stage.hi = {out.view.hi.x + m, 0, out.view.hi.z + m};
  // The view is the content, not the stage: the stage's margin runs out of the picture like a
  // floor would, and the characters get the pixels.
  return out;
}

Scene build_scene(const std::vector<TrackView>& views, const SceneOptions& o) {
  Scene s;
  s.background = o.background;
  float max_height = 0;
  Bounds content;
  for (const TrackView& v : views) {
    const ClipTrack& t = *v.track;
    const int f = std::clamp(v.frame, 0, t.frame_count - 1);
    const float h = t.height;
    max_height = std::max(max_height, h);
    const int w = window_frames(t, o.trajectory_window_s);
    SceneSkeleton info;
    info.name = t.name;
    info.colour = v.colour;
    info.frame = f;
    info.feet = t.feet;
    info.joint_radius = kJointRadius * h;
    info.footprint_radius = kFootprintRadius * h;
    for (int j = 0; j < t.joint_count; ++j) info.joint_positions.push_back(t.position(f, j) + v.offset);

    const bool mesh = t.mesh && o.mesh;
    if (mesh) {
      MeshInstance mi;
      mi.mesh = t.mesh;
      const glm::mat4 shift = glm::translate(glm::mat4(1), v.offset);
      const glm::mat4* m = t.skin_at(f);
      mi.joints.reserve(static_cast<size_t>(t.joint_count));
      for (int j = 0; j < t.joint_count; ++j) mi.joints.push_back(shift * m[j]);
      const Bounds box = mesh_bounds(t, f);
      mi.bounds.add(box.lo + v.offset);
      mi.bounds.add(box.hi + v.offset);
      content.add(mi.bounds);
      s.meshes.push_back(std::move(mi));
    }
    if (o.bones || !mesh) {  // a track without a mesh always shows its skeleton
      if (o.ghost_every > 0) {
        const glm::vec4 ghost = fade(v.colour, o.background, kGhostFade);
        for (int g = f - (w / o.ghost_every) * o.ghost_every; g <= f + w; g += o.ghost_every)
          if (g != f && g >= 0 && g < t.frame_count) add_pose(s, t, g, v.offset, ghost, kGhostScale);
      }
      add_pose(s, t, f, v.offset, v.colour, 1);
    }

    for (size_t k = 0; k < t.feet.size(); ++k) {
      const bool contact = t.in_contact(f, static_cast<int>(k));
      const glm::vec3 p = t.position(f, t.feet[k]) + v.offset;
      info.foot_in_contact.push_back(contact);
      info.footprints.push_back({p.x, 0, p.z});
      if (!contact || !o.contacts) continue;
      s.footprints.push_back({info.footprints.back(), info.footprint_radius, o.contact_colour});
      if (o.bones || !mesh) s.joints.push_back({p, kJointRadius * h * kContactJointScale, o.contact_colour});
    }
    s.skeletons.push_back(std::move(info));
  }
  for (const SphereInstance& j : s.joints) content.add(j.centre, j.radius);
  Bounds stage = o.stage;
  if (stage.empty() && !content.empty()) {
    const float m = kStageMargin * max_height;
    stage.lo = {content.lo.x - m, 0, content.lo.z - m};
    stage.hi = {content.hi.x + m, 0, content.hi.z + m};
  }
  // Paths are cut at the stage's edge: they can be far longer than the skeletons are tall.
  if (o.trajectories && !stage.empty())
    for (const TrackView& v : views) {
      const ClipTrack& t = *v.track;
      const int f = std::clamp(v.frame, 0, t.frame_count - 1), w = window_frames(t, o.trajectory_window_s);
      const glm::vec4 past = fade(v.colour, o.background, 0.55f);
      for (int g = std::max(0, f - w); g < std::min(t.frame_count - 1, f + w); ++g) {
        glm::vec3 a = t.root_path[g] + v.offset, b = t.root_path[g + 1] + v.offset;
        if (!clip_to_stage(stage, a, b)) continue;
        const bool future = g >= f;
        add_ribbon(s.path_triangles, a, b, (future ? kFutureHalfWidth : kPastHalfWidth) * t.height, future ? v.colour : past);
      }
    }
  if (o.grid && !stage.empty()) add_grid(s, stage, max_height);
  s.bounds = content;
  s.bounds.add(stage);
  return s;
}

glm::vec4 track_colour(int index) {
  static const glm::vec4 kColours[] = {{0.30f, 0.56f, 0.96f, 1}, {0.96f, 0.50f, 0.20f, 1}, {0.40f, 0.80f, 0.45f, 1},
                                       {0.80f, 0.40f, 0.85f, 1}};
  return kColours[static_cast<size_t>(index) % 4];
}

int frame_at_time(const ClipTrack& track, double time_s) {
  const long f = std::lround(time_s * track.fps);
  const long n = track.frame_count;
  return static_cast<int>(((f % n) + n) % n);
}

}  // namespace p2m::render
