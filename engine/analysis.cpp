// Skeleton analysis: the structural and pose facts later stages rely on (chains, feet, sizes).
#include "engine/analysis.h"

#include <algorithm>
#include <cmath>

#include "engine/kinematics.h"

namespace p2m::engine {

namespace {

// Joints' world positions on a bounded sample of frames: enough to judge the ground and feet
// without running FK over a 5000-frame clip.
std::vector<std::vector<Vec3>> sampled_positions(const Skeleton& sk, const Motion& m, int max_samples) {
  std::vector<std::vector<Vec3>> out;
  const int n = m.frame_count();
  const int step = std::max(1, n / max_samples);
  for (int f = 0; f < n; f += step) out.push_back(world_pose(sk, m, f).positions);
  return out;
}

std::vector<Chain> find_chains(const Skeleton& sk) {
  std::vector<Chain> chains;
  for (int start = 0; start < sk.joint_count(); ++start) {
    const bool branches = start == 0 || sk.children(start).size() > 1;
    if (!branches) continue;
    for (int child : sk.children(start)) {
      Chain c;
      c.start = start;
      int j = child;
      while (true) {
        c.joints.push_back(j);
        if (sk.children(j).size() != 1) break;
        j = sk.children(j)[0];
      }
      c.ends_at_leaf = sk.is_leaf(c.joints.back());
      chains.push_back(std::move(c));
    }
  }
  return chains;
}

// Scores how well `axis` works as "up": the root stands above its two lowest leaves, and those
// two leaves are level with each other (feet on one ground plane).
double up_score(const Skeleton& sk, const std::vector<Vec3>& p, int axis) {
  std::vector<double> leaf_h;
  for (int j = 0; j < sk.joint_count(); ++j)
    if (sk.is_leaf(j)) leaf_h.push_back(p[j][axis]);
  if (leaf_h.size() < 2) return 0;
  std::sort(leaf_h.begin(), leaf_h.end());
  const double gap = p[0][axis] - 0.5 * (leaf_h[0] + leaf_h[1]);
  return gap - 2.0 * std::fabs(leaf_h[1] - leaf_h[0]);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

SkeletonAnalysis analyze_skeleton(const Skeleton& sk, const Motion& motion, std::optional<UpAxis> known_up) {
  SkeletonAnalysis a;
  const int n = sk.joint_count();
  // Poses come from the clip itself (up to 200 evenly spaced frames): a file's zero pose is
  // often not a standing pose (LaFAN1's lies down, MANN's lifts the front paws), while the
  // typical frame of a clip stands on the ground. Medians keep a few odd frames from deciding.
  const auto frames = sampled_positions(sk, motion.frame_count() > 0 ? motion : Motion::rest_pose(sk), 200);

  std::vector<double> score_y, score_z;
  for (const auto& p : frames) {
    score_y.push_back(up_score(sk, p, 1));
    score_z.push_back(up_score(sk, p, 2));
  }
  a.up = known_up ? *known_up : median(score_z) > 1.5 * std::max(0.0, median(score_y)) ? UpAxis::Z : UpAxis::Y;
  const int up = up_index(a.up);

  a.chains = find_chains(sk);
  for (int j = 0; j < n; ++j)
    if (sk.is_leaf(j) && j != 0) a.end_effectors.push_back(j);

  // h_j: bone lengths from the root down to j's parent (the root's and j's own bones excluded).
  // A bone is the joint's local translation: its offset, or, where position channels animate it
  // (Truebones writes 6 channels on every joint), its typical animated length.
  a.chain_length.assign(n, 0.0);
  std::vector<double> through(n, 0.0);  // including j's own bone
  const int step = std::max(1, motion.frame_count() / 200);
  for (int j = 1; j < n; ++j) {
    double bone = length(sk.rest_offset(j));
    if (sk.has_position_channels(j) && motion.frame_count() > 0) {
      std::vector<double> lengths;
      for (int f = 0; f < motion.frame_count(); f += step) lengths.push_back(length(motion.translation(f, j)));
      bone = median(lengths);
    }
    const int p = sk.parent(j);
    a.chain_length[j] = through[p];
    through[j] = through[p] + bone;
  }

  std::vector<double> ground_per_frame, extent_per_frame;
  for (const auto& p : frames) {
    Vec3 lo = p[0], hi = p[0];
    for (const Vec3& q : p)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q[k]);
        hi[k] = std::max(hi[k], q[k]);
      }
    ground_per_frame.push_back(lo[up]);
    extent_per_frame.push_back(hi[up] - lo[up]);
    if (&p == &frames.front()) a.rest_extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  }
  const double ground = median(ground_per_frame), vertical_extent = median(extent_per_frame);

  // Feet: leaves that spend at least a quarter of the clip within 15 % of the typical vertical
  // extent from the ground (a gallop keeps paws up half the time). Head: the non-foot leaf that
  // is typically highest.
  std::vector<double> typical_height(n, 0.0);
  for (int e : a.end_effectors) {
    std::vector<double> h;
    for (const auto& p : frames) h.push_back(p[e][up] - ground);
    typical_height[e] = median(h);
    std::nth_element(h.begin(), h.begin() + h.size() / 4, h.end());
    if (h[h.size() / 4] <= 0.15 * vertical_extent + 1e-12) a.feet.push_back(e);
  }
  // h(foot) is the shortest foot chain: the hind leg of a quadruped, whose front paws hang from
  // the spine and would count the spine twice.
  // A low-hanging tail reaches the ground too; a limb is long. Keep candidates whose own chain
  // (from the joint it hangs from, its last bone included) is at least 60 % of the longest.
  std::vector<double> limb(n, 0.0);
  for (const Chain& c : a.chains)
    for (int j : c.joints) limb[j] = through[j] - through[c.start];
  double longest = 0;
  for (int f : a.feet) longest = std::max(longest, limb[f]);
  std::erase_if(a.feet, [&](int f) { return limb[f] < 0.6 * longest; });
  double h_foot = a.feet.empty() ? 0 : 1e300, h_head = 0, best_up = -1e300;
  for (int f : a.feet) h_foot = std::min(h_foot, a.chain_length[f]);
  for (int e : a.end_effectors) {
    if (std::find(a.feet.begin(), a.feet.end(), e) != a.feet.end()) continue;
    if (typical_height[e] > best_up) {
      best_up = typical_height[e];
      h_head = a.chain_length[e];
    }
  }
  a.height = h_foot + h_head;
  if (!(a.height > 0)) a.height = std::max(vertical_extent, a.rest_extent);
  if (!(a.height > 0)) a.height = 1.0;  // a single point: keep ratios finite

  // Units from the size a creature plausibly has: metres below 3 units, cm below 2500, else mm.
  const double size = std::max(a.height, vertical_extent);
  if (size < 3.0) {
    a.units_guess = "m";
    a.metres_per_unit = 1.0;
  } else if (size < 2500.0) {
    a.units_guess = "cm";
    a.metres_per_unit = 0.01;
  } else {
    a.units_guess = "mm";
    a.metres_per_unit = 0.001;
  }
  return a;
}

std::vector<unsigned char> foot_contacts(const Skeleton& sk, const Motion& m, const std::vector<int>& feet,
                                         double height, double epsilon, double rate_fps) {
  const int nf = m.frame_count();
  const size_t k = feet.size();
  std::vector<unsigned char> c(static_cast<size_t>(nf) * k, 0);
  if (nf == 0 || k == 0 || !(height > 0)) return c;
  // Displacement per frame, rescaled to displacement per 1/rate_fps seconds.
  const double per_rate_frame = m.fps() / rate_fps;
  std::vector<Vec3> prev(k);
  for (int f = 0; f < nf; ++f) {
    const WorldPose p = world_pose(sk, m, f);
    for (size_t i = 0; i < k; ++i) {
      const Vec3 e = p.positions[feet[i]];
      if (f > 0 && length(e - prev[i]) * per_rate_frame / height < epsilon) c[static_cast<size_t>(f) * k + i] = 1;
      prev[i] = e;
    }
  }
  return c;
}

std::vector<Vec3> root_trajectory(const Motion& m, UpAxis up) {
  std::vector<Vec3> out(m.frame_count());
  for (int f = 0; f < m.frame_count(); ++f) {
    out[f] = m.root_translation(f);
    out[f][up_index(up)] = 0;
  }
  return out;
}

}  // namespace p2m::engine
