// Foot lock, step by step: contacts -> pins -> weights -> targets -> root offset -> leg IK per frame.
#include "retarget/foot_lock.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/check.h"
#include "engine/kinematics.h"

namespace p2m::retarget {
namespace {

using engine::Vec3;

Status fail(const std::string& what, const std::string& expected = {}, const std::string& found = {}) {
  return Status::error(format_error("foot lock", 0, what, expected, found));
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Vec3 horizontal(Vec3 v, int up) {
  v[up] = 0;
  return v;
}

// The shortest a leg's link may be, as a share of the leg's bone lengths, for the IK to aim it.
constexpr double kShortestLink = 0.02;

double bone_length_sum(const engine::Skeleton& sk, const std::vector<int>& chain) {
  double total = 0;
  for (size_t i = 1; i < chain.size(); ++i) total += engine::length(sk.rest_offset(chain[i]));
  return total;
}

// Running min (or max) over [t - radius, t + radius], clipped at the ends.
std::vector<double> running_extreme(const std::vector<double>& v, int radius, bool take_min) {
  const int n = static_cast<int>(v.size());
  std::vector<double> out(v.size());
  for (int t = 0; t < n; ++t) {
    double e = v[t];
    for (int s = std::max(0, t - radius); s <= std::min(n - 1, t + radius); ++s) e = take_min ? std::min(e, v[s]) : std::max(e, v[s]);
    out[t] = e;
  }
  return out;
}

// Mean over [t - radius, t + radius], clipped at the ends (a constant stays constant).
std::vector<double> box_filter(const std::vector<double>& v, int radius) {
  const int n = static_cast<int>(v.size());
  std::vector<double> out(v.size());
  for (int t = 0; t < n; ++t) {
    double sum = 0;
    int count = 0;
    for (int s = std::max(0, t - radius); s <= std::min(n - 1, t + radius); ++s, ++count) sum += v[s];
    out[t] = sum / count;
  }
  return out;
}

// A leg's knee axis (limb root -> knee -> next) where the input bends it most, in the limb root's frame:
// a hinge's axis stays put in the thigh, so it tells a straightened leg which way to bend again.
Vec3 knee_axis(const engine::Skeleton& sk, const engine::Motion& motion, const std::vector<Vec3>& world,
               const std::vector<int>& chain) {
  if (chain.size() < 3) return {};
  const size_t joints = static_cast<size_t>(sk.joint_count());
  double best = 0;
  int best_frame = -1;
  Vec3 best_axis;
  for (int t = 0; t < motion.frame_count(); ++t) {
    const Vec3* p = &world[static_cast<size_t>(t) * joints];
    const Vec3 axis = engine::cross(p[chain[1]] - p[chain[0]], p[chain[2]] - p[chain[1]]);
    if (engine::length(axis) > best) {
      best = engine::length(axis);
      best_frame = t;
      best_axis = axis;
    }
  }
  if (best_frame < 0) return {};
  const engine::WorldPose pose = engine::world_pose(sk, motion, best_frame);
  return engine::rotate(engine::conjugate(pose.rotations[chain[0]]), engine::normalize(best_axis));
}

// Soft reach: beyond `soft` of the leg's length the distance to the target is eased toward the full length
// instead of clamped, so a knee straightening toward a target at the edge of reach slows down rather than
// snapping (near full extension the knee moves as the square root of the distance left).
Vec3 soft_target(Vec3 limb_root, Vec3 target, double length, double soft) {
  const double d = engine::length(target - limb_root), d0 = soft * length;
  if (soft >= 1 || d <= d0) return target;
  const double eased = d0 + (length - d0) * (1 - std::exp(-(d - d0) / (length - d0)));
  return limb_root + (target - limb_root) * (eased / d);
}

}  // namespace

Status FootLockInput::validate() const {
  if (!skeleton || !motion) return fail("no skeleton or motion given");
  const int joints = skeleton->joint_count(), frames = motion->frame_count();
  if (motion->joint_count() != joints)
    return fail("the motion does not fit the skeleton", std::to_string(joints) + " joints", std::to_string(motion->joint_count()));
  if (!(std::isfinite(height) && height > 0)) return fail("bad target height H", "a positive number", std::to_string(height));
  if (!std::isfinite(ground_height)) return fail("bad ground height", "a finite number", std::to_string(ground_height));
  if (floor_height && !std::isfinite(*floor_height))
    return fail("bad floor height", "a finite number", std::to_string(*floor_height));
  if (body_joint < 0 || body_joint >= joints)
    return fail("body joint index out of range", "0.." + std::to_string(joints - 1), std::to_string(body_joint));
  std::vector<int> owner(static_cast<size_t>(joints), -1);
  for (size_t k = 0; k < feet.size(); ++k) {
    const FootLockFoot& f = feet[k];
    const std::string which = "foot " + std::to_string(k);
    if (f.joint < 0 || f.joint >= joints)
      return fail(which + ": joint index out of range", "0.." + std::to_string(joints - 1), std::to_string(f.joint));
    if (!(std::isfinite(f.sole) && f.sole >= 0))
      return fail(which + ": bad sole height", "a finite number >= 0", std::to_string(f.sole));
    if (static_cast<int>(f.contact.size()) != frames)
      return fail(which + ": contact labels do not cover the motion", std::to_string(frames) + " frames",
                  std::to_string(f.contact.size()));
    const std::vector<int> chain = leg_chain(*skeleton, f.joint, f.limb_root);
    if (chain.size() < 2 || bone_length_sum(*skeleton, chain) <= 0)
      return fail(which + ": no leg above '" + skeleton->name(f.joint) + "'",
                  "a limb root that is an ancestor with at least one bone of non-zero length between",
                  f.limb_root < 0 ? "none" : "'" + skeleton->name(f.limb_root) + "'");
    for (int j : chain) {
      if (owner[j] >= 0)
        return fail(which + ": its leg shares joint '" + skeleton->name(j) + "' with foot " + std::to_string(owner[j]),
                    "legs with no joint in common");
      owner[j] = static_cast<int>(k);
    }
  }
  return Status::ok();
}

std::vector<ContactInterval> contact_intervals(const std::vector<unsigned char>& contact, const FootLockOptions& o) {
  std::vector<ContactInterval> runs;  // label runs [first, last]
  const int n = static_cast<int>(contact.size());
  for (int t = 0; t < n; ++t) {
    if (!contact[t]) continue;
    if (!runs.empty() && t - runs.back().last - 1 <= o.gap_frames)
      runs.back().last = t;
    else
      runs.push_back({t, t});
  }
  std::vector<ContactInterval> out;
  for (const ContactInterval& r : runs)
    if (r.last - r.first + 1 >= o.min_contact_frames) out.push_back({std::max(0, r.first - 1), r.last});
  return out;
}

std::vector<int> ik_chain(const std::vector<int>& leg, bool keep_foot_bend) {
  if (!keep_foot_bend || leg.size() < 4) return leg;
  std::vector<int> chain = leg;
  chain.erase(chain.end() - 2);
  return chain;
}

std::vector<int> leg_chain(const engine::Skeleton& sk, int foot, int limb_root) {
  if (foot < 0 || foot >= sk.joint_count()) return {};
  std::vector<int> up_chain = {foot};
  if (limb_root < 0) {
    // Climb while the parent carries nothing but this leg (and is not the skeleton's root).
    int j = foot;
    while (sk.parent(j) >= 0 && sk.parent(sk.parent(j)) >= 0 && sk.children(sk.parent(j)).size() == 1) {
      j = sk.parent(j);
      up_chain.push_back(j);
    }
  } else {
    int j = foot;
    while (j != limb_root) {
      j = sk.parent(j);
      if (j < 0) return {};
      up_chain.push_back(j);
    }
  }
  return {up_chain.rbegin(), up_chain.rend()};
}

std::vector<Vec3> pin_positions(const std::vector<Vec3>& track, const std::vector<ContactInterval>& intervals, int up,
                                double ground) {
  std::vector<Vec3> pins;
  for (const ContactInterval& c : intervals) {
    Vec3 mean{};
    for (int t = c.first; t <= c.last; ++t) mean += horizontal(track[t], up);
    mean = mean / static_cast<double>(c.last - c.first + 1);
    mean[up] = ground;
    pins.push_back(mean);
  }
  return pins;
}

std::vector<Vec3> lock_offsets(const std::vector<Vec3>& track, const std::vector<ContactInterval>& intervals,
                               const std::vector<Vec3>& pins, int blend) {
  const int frames = static_cast<int>(track.size());
  std::vector<Vec3> out(track.size());
  // A fade over `blend` frames: 1 at distance 0 from the contact, 0 from distance blend + 1 on.
  auto fade = [&](int gap) { return smoothstep(1.0 - static_cast<double>(gap) / (blend + 1)); };
  for (size_t k = 0; k < intervals.size(); ++k) {
    const ContactInterval& c = intervals[k];
    for (int t = c.first; t <= c.last; ++t) out[t] = pins[k] - track[t];
    const Vec3 at_end = pins[k] - track[c.last];
    const int next = k + 1 < intervals.size() ? intervals[k + 1].first : frames + blend + 1;
    const int gap = next - c.last;  // steps from this contact's last frame to the next one's first
    if (k + 1 < intervals.size() && gap - 1 <= 2 * blend) {
      const Vec3 at_start = pins[k + 1] - track[next];
      for (int t = c.last + 1; t < next; ++t) {
        const double s = smoothstep(static_cast<double>(t - c.last) / gap);
        out[t] = at_end * (1 - s) + at_start * s;
      }
    } else {
      for (int t = c.last + 1; t <= std::min(frames - 1, c.last + blend); ++t) out[t] += at_end * fade(t - c.last);
      if (k + 1 < intervals.size()) {
        const Vec3 at_start = pins[k + 1] - track[next];
        for (int t = std::max(c.last + 1, next - blend); t < next; ++t) out[t] += at_start * fade(next - t);
      }
    }
  }
  if (!intervals.empty()) {
    const ContactInterval& c = intervals.front();
    const Vec3 at_start = pins.front() - track[c.first];
    for (int t = std::max(0, c.first - blend); t < c.first; ++t) out[t] += at_start * fade(c.first - t);
  }
  return out;
}

std::vector<Vec3> foot_targets(const std::vector<Vec3>& track, const std::vector<Vec3>& offsets, int up, double ground,
                               bool keep_above) {
  std::vector<Vec3> out(track.size());
  for (size_t t = 0; t < track.size(); ++t) {
    Vec3 p = track[t] + offsets[t];
    if (keep_above) p[up] = std::max(p[up], ground);
    out[t] = p;
  }
  return out;
}

double root_offset(const std::vector<LegReach>& legs, int up) {
  if (legs.empty()) return 0;
  // Each leg allows offsets [lo, hi]: its limb root at least high enough above the target not to fold past
  // min_span, at most high enough not to stretch past max_span. Out of horizontal reach, level is best.
  std::vector<double> lo(legs.size()), hi(legs.size());
  for (size_t k = 0; k < legs.size(); ++k) {
    const LegReach& l = legs[k];
    const double dv = l.limb_root[up] - l.target[up];
    const double dh = engine::length(horizontal(l.limb_root - l.target, up));
    if (dh >= l.max_span) {
      lo[k] = hi[k] = -dv;
    } else {
      lo[k] = l.min_span > 0 ? -dv + std::sqrt(std::max(0.0, l.min_span * l.min_span - dh * dh))
                             : -dv - std::sqrt(l.max_span * l.max_span - dh * dh);
      hi[k] = -dv + std::sqrt(l.max_span * l.max_span - dh * dh);
    }
  }
  const double max_lo = *std::max_element(lo.begin(), lo.end()), min_hi = *std::min_element(hi.begin(), hi.end());
  if (max_lo <= min_hi) return std::clamp(0.0, max_lo, min_hi);
  // No offset serves every leg: minimise the summed squared shortfall, a convex function of the offset.
  auto cost = [&](double d) {
    double c = 0;
    for (size_t k = 0; k < legs.size(); ++k) {
      const double s = std::max(0.0, lo[k] - d) + std::max(0.0, d - hi[k]);
      c += s * s;
    }
    return c;
  };
  double a = min_hi, b = max_lo;
  for (int i = 0; i < 100; ++i) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    if (cost(m1) <= cost(m2))
      b = m2;
    else
      a = m1;
  }
  return 0.5 * (a + b);
}

namespace {

// Solves the symmetric positive definite 3x3 system a x = b (Cholesky).
Vec3 solve_spd3(const double (&a)[3][3], Vec3 b) {
  double l[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j <= i; ++j) {
      double s = a[i][j];
      for (int k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      l[i][j] = i == j ? std::sqrt(std::max(s, 1e-300)) : s / l[j][j];
    }
  double y[3], x[3];
  for (int i = 0; i < 3; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= l[i][k] * y[k];
    y[i] = s / l[i][i];
  }
  for (int i = 2; i >= 0; --i) {
    double s = y[i];
    for (int k = i + 1; k < 3; ++k) s -= l[k][i] * x[k];
    x[i] = s / l[i][i];
  }
  return {x[0], x[1], x[2]};
}

}  // namespace

Vec3 root_shift(const std::vector<LegReach>& legs, int up, double horizontal_cost) {
  Vec3 d{0, 0, 0};
  if (legs.empty()) return d;
  Vec3 weight{horizontal_cost, horizontal_cost, horizontal_cost};
  weight[up] = 1;
  double scale = 0;
  for (const LegReach& l : legs) scale = std::max(scale, l.max_span);
  // A penalty whose weight grows, each stage Gauss-Newton from the last with a backtracking line search: the
  // spans are balls around the targets (a convex set, minus the min_span holes, which make a plain
  // Gauss-Newton step overshoot), so this ends on the least-cost point of their intersection, or, when they
  // do not meet, where the weighted shortfalls balance.
  auto violation = [&](const LegReach& l, Vec3 at, Vec3* direction) {
    const Vec3 v = l.limb_root + at - l.target;
    const double len = engine::length(v);
    if (len <= 1e-12 * scale) return 0.0;
    if (direction) *direction = v / len;
    return len > l.max_span ? len - l.max_span : (len < l.min_span ? len - l.min_span : 0.0);
  };
  // A leg with a min_span also keeps its limb root above its target, as root_offset does.
  auto below = [&](const LegReach& l, Vec3 at) {
    return l.min_span > 0 ? std::min(0.0, (l.limb_root + at - l.target)[up]) : 0.0;
  };
  for (const double penalty : {1e2, 1e4, 1e6, 1e8}) {
    auto objective = [&](Vec3 at) {
      double f = 0;
      for (int i = 0; i < 3; ++i) f += weight[i] * at[i] * at[i];
      for (const LegReach& l : legs) f += penalty * (std::pow(violation(l, at, nullptr), 2) + std::pow(below(l, at), 2));
      return f;
    };
    for (int iteration = 0; iteration < 30; ++iteration) {
      double a[3][3] = {};
      Vec3 g{0, 0, 0};
      for (int i = 0; i < 3; ++i) {
        a[i][i] = weight[i];
        g[i] = weight[i] * d[i];
      }
      for (const LegReach& l : legs) {
        if (const double b = below(l, d); b != 0) {
          a[up][up] += penalty;
          g[up] += penalty * b;
        }
        Vec3 u{0, 0, 0};
        const double v = violation(l, d, &u);
        if (v == 0) continue;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) a[i][j] += penalty * u[i] * u[j];
        g = g + u * (penalty * v);
      }
      Vec3 step = solve_spd3(a, -g);
      const double before = objective(d);
      int halvings = 0;
      while (objective(d + step) > before && halvings++ < 40) step = step * 0.5;
      if (halvings > 40) break;  // no descent along the step: converged as far as rounding allows
      d = d + step;
      if (engine::length(step) <= 1e-12 * scale) break;
    }
  }
  return d;
}

std::vector<double> smooth_root_offsets(const std::vector<double>& offsets, int radius) {
  if (radius <= 0 || offsets.empty()) return offsets;
  std::vector<double> down(offsets.size()), up(offsets.size());
  for (size_t t = 0; t < offsets.size(); ++t) {
    down[t] = std::min(offsets[t], 0.0);
    up[t] = std::max(offsets[t], 0.0);
  }
  // After the running extreme over 2r, every sample a 2r-wide double box sees demands at least as much.
  down = box_filter(box_filter(running_extreme(down, 2 * radius, true), radius), radius);
  up = box_filter(box_filter(running_extreme(up, 2 * radius, false), radius), radius);
  std::vector<double> out(offsets.size());
  for (size_t t = 0; t < offsets.size(); ++t) out[t] = down[t] + up[t];
  return out;
}

std::vector<int> body_floor_joints(const engine::Skeleton& sk, int body_joint, const std::vector<std::vector<int>>& legs) {
  const int n = sk.joint_count();
  std::vector<unsigned char> in_leg(static_cast<size_t>(n), 0);
  std::vector<int> leg_parents;
  for (const std::vector<int>& leg : legs) {
    for (int j : leg) in_leg[j] = 1;
    if (!leg.empty() && sk.parent(leg.front()) >= 0) leg_parents.push_back(sk.parent(leg.front()));
  }
  const std::vector<unsigned char> carries = engine::joints_and_ancestors(sk, leg_parents),
                                   below_body = engine::joints_below(sk, {body_joint});
  std::vector<int> out;
  for (int j = 0; j < n; ++j) {
    if ((j != body_joint && !below_body[j]) || in_leg[j]) continue;  // the subtree the root offset moves
    const int p = sk.parent(j);
    if (carries[j] || (p >= 0 && carries[p])) out.push_back(j);
  }
  return out;
}

std::vector<double> body_floor_offsets(const std::vector<Vec3>& world, int joints_per_frame, const std::vector<int>& joints,
                                       int up, double ground) {
  const size_t per = static_cast<size_t>(joints_per_frame);
  const size_t frames = per ? world.size() / per : 0;
  std::vector<double> out(frames, -std::numeric_limits<double>::infinity());
  for (size_t t = 0; t < frames; ++t)
    for (int j : joints) out[t] = std::max(out[t], ground - world[t * per + static_cast<size_t>(j)][up]);
  return out;
}

Result<engine::Motion> foot_lock(const FootLockInput& in, const FootLockOptions& o) {
  if (auto s = in.validate(); !s) return s;
  const engine::Skeleton& sk = *in.skeleton;
  const engine::Motion& motion = *in.motion;
  const int frames = motion.frame_count();
  const size_t joints = static_cast<size_t>(sk.joint_count());
  const int up = engine::up_index(in.up);
  const std::vector<Vec3> world = engine::clip_world_positions(sk, motion);
  auto at = [&](int t, int j) { return world[static_cast<size_t>(t) * joints + static_cast<size_t>(j)]; };

  struct Leg {
    std::vector<int> chain;  // ik_chain: what the IK moves
    std::vector<double> length;  // per frame: the chain's length, its links as the input pose has them
    // Per frame, the fraction of its length beyond which the leg's reach is eased: the soft reach, or the
    // input's own span plus the reach margin where the leg is straighter than that (at most the hard
    // reach). With the soft reach alone a creature that walks on nearly straight legs (the Fox: hips 0.37 H
    // over its feet in its own walk) was lowered into a crouch (0.30 H) to bring every leg within 0.9 of
    // its length.
    std::vector<double> soft;
    std::vector<Vec3> targets;
    Vec3 knee_axis_local;  // the knee's bend axis in the limb root's frame, from the most bent frame
  };
  std::vector<Leg> legs;
  std::vector<std::vector<int>> whole_legs;  // limb root to foot, whatever the IK moves
  whole_legs.reserve(in.feet.size());
  for (const FootLockFoot& f : in.feet) {
    Leg leg;
    const std::vector<int>& whole = whole_legs.emplace_back(leg_chain(sk, f.joint, f.limb_root));
    leg.chain = ik_chain(whole, o.keep_foot_bend);
    // A link over a kept joint is as long as that joint's bend makes it, frame by frame; the others are
    // bones. A foot folded back onto the knee would leave that link too short to aim: then the whole leg.
    const auto link_lengths = [&](const std::vector<int>& chain, std::vector<double>* sums) {
      double shortest = std::numeric_limits<double>::infinity();
      sums->assign(static_cast<size_t>(frames), 0.0);
      for (int t = 0; t < frames; ++t)
        for (size_t i = 1; i < chain.size(); ++i) {
          const double l = engine::length(at(t, chain[i]) - at(t, chain[i - 1]));
          (*sums)[t] += l;
          shortest = std::min(shortest, l);
        }
      return shortest;
    };
    if (link_lengths(leg.chain, &leg.length) < kShortestLink * bone_length_sum(sk, whole)) {
      leg.chain = whole;
      link_lengths(leg.chain, &leg.length);
    }
    std::vector<Vec3> track(static_cast<size_t>(frames));
    for (int t = 0; t < frames; ++t) track[t] = at(t, f.joint);
    const std::vector<ContactInterval> intervals = contact_intervals(f.contact, o);
    const double planted_height = in.ground_height + f.sole;
    const std::vector<Vec3> pins = pin_positions(track, intervals, up, planted_height);
    leg.knee_axis_local = knee_axis(sk, motion, world, leg.chain);
    leg.targets = foot_targets(track, lock_offsets(track, intervals, pins, o.blend_frames), up, planted_height,
                               o.keep_swing_above_ground);
    leg.soft.resize(static_cast<size_t>(frames));
    const double soft = std::min(o.max_reach, o.soft_reach);
    for (int t = 0; t < frames; ++t) {
      const double span = engine::length(at(t, leg.chain.back()) - at(t, leg.chain.front()));
      leg.soft[t] = leg.length[t] > 0 ? std::clamp(span / leg.length[t] + o.reach_margin, soft, std::max(soft, o.max_reach)) : soft;
    }
    legs.push_back(std::move(leg));
  }

  // Only legs whose foot has somewhere else to be ask anything of the root; it lowers them to within the
  // soft reach too, so the easing only acts where no root height serves every leg.
  const double still = 1e-9 * in.height;
  const bool shift_along_ground = o.horizontal_root_cost > 0;
  std::vector<std::vector<LegReach>> reach(static_cast<size_t>(frames));
  for (int t = 0; t < frames; ++t)
    for (const Leg& leg : legs) {
      const Vec3 foot = at(t, leg.chain.back()), hip = at(t, leg.chain.front());
      if (engine::length(leg.targets[t] - foot) <= still) continue;
      const double span = engine::length(foot - hip);
      // A leg the input holds above its limb root (tucked up, reaching forward) sets no floor on the root.
      const bool hanging = (hip - foot)[up] > 0;
      reach[t].push_back({hip, leg.targets[t], hanging ? std::min(o.min_reach * leg.length[t], span) : 0.0,
                          leg.soft[t] * leg.length[t]});
    }
  // Along the ground first (smoothed plainly: it only eases what the vertical part must do), then up and
  // down exactly as far as the legs still need with the body moved along.
  std::vector<Vec3> along(static_cast<size_t>(frames), Vec3{0, 0, 0});
  if (shift_along_ground) {
    for (int t = 0; t < frames; ++t) along[t] = horizontal(root_shift(reach[t], up, o.horizontal_root_cost), up);
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == up) continue;
      std::vector<double> c(static_cast<size_t>(frames));
      for (int t = 0; t < frames; ++t) c[t] = along[t][axis];
      c = box_filter(box_filter(c, o.root_smooth_frames), o.root_smooth_frames);
      for (int t = 0; t < frames; ++t) along[t][axis] = c[t];
    }
  }
  std::vector<double> offsets(static_cast<size_t>(frames), 0.0);
  for (int t = 0; t < frames; ++t) {
    for (LegReach& l : reach[t]) l.limb_root = l.limb_root + along[t];
    offsets[t] = root_offset(reach[t], up);
  }
  offsets = smooth_root_offsets(offsets, o.root_smooth_frames);
  // After the smoothing, which could let a lowering next door pull a raised frame down again; the floor
  // follows joint heights, so it is continuous and the clamp adds no jump.
  if (o.keep_body_above_ground) {
    const std::vector<double> floor =
        body_floor_offsets(world, static_cast<int>(joints), body_floor_joints(sk, in.body_joint, whole_legs), up,
                           in.floor_height.value_or(in.ground_height));
    for (int t = 0; t < frames; ++t) offsets[t] = std::max(offsets[t], floor[t]);
  }

  engine::MotionDesc desc = motion.desc();
  std::vector<Vec3> lt(joints), wp(joints);
  std::vector<engine::Quat> lr(joints), wr(joints);
  std::vector<Vec3> old_p, new_p;
  for (int t = 0; t < frames; ++t) {
    const size_t base = static_cast<size_t>(t) * joints;
    std::copy_n(desc.local_translations.begin() + static_cast<std::ptrdiff_t>(base), joints, lt.begin());
    std::copy_n(desc.local_rotations.begin() + static_cast<std::ptrdiff_t>(base), joints, lr.begin());
    engine::ForwardKinematicsJob fk{&sk, lt, lr, wp, wr};
    // The body moves in world space, applied in its joint's parent frame (a ground root turns with the heading).
    Vec3 lift = along[t];
    lift[up] = offsets[t];
    if (const int parent = sk.parent(in.body_joint); parent >= 0) {
      P2M_CHECK(fk.run(), "foot_lock sizes its FK buffers from the validated skeleton");
      lift = engine::rotate(engine::conjugate(wr[parent]), lift);
    }
    lt[in.body_joint] = lt[in.body_joint] + lift;
    P2M_CHECK(fk.run(), "foot_lock sizes its FK buffers from the validated skeleton");
    for (const Leg& leg : legs) {
      if (engine::length(wp[leg.chain.back()] - leg.targets[t]) <= o.ik_tolerance * leg.length[t]) continue;
      old_p.resize(leg.chain.size());
      new_p.resize(leg.chain.size());
      for (size_t i = 0; i < leg.chain.size(); ++i) old_p[i] = wp[leg.chain[i]];
      engine::LegIkJob ik;
      ik.positions = old_p;
      ik.target = soft_target(old_p.front(), leg.targets[t], leg.length[t], leg.soft[t]);
      ik.bend_hint = engine::rotate(wr[leg.chain[0]], leg.knee_axis_local);
      ik.iterations = o.ik_iterations;
      ik.tolerance = o.ik_tolerance;
      ik.solved_positions = new_p;
      if (!ik.validate()) return fail("frame " + std::to_string(t) + ": leg IK got a degenerate leg");
      ik.run();
      // Legs share no joint (validate), so each reads the frame's world rotations as FK left them.
      engine::LegRotationJob back{&sk, leg.chain, old_p, new_p, wr, lr};
      back.run();
    }
    desc.local_translations[base + static_cast<size_t>(in.body_joint)] = lt[in.body_joint];  // IK turns, never moves
    std::copy(lr.begin(), lr.end(), desc.local_rotations.begin() + static_cast<std::ptrdiff_t>(base));
  }
  return engine::Motion::build(std::move(desc), sk, "foot lock");
}

}  // namespace p2m::retarget
