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

}  // namespace

SkeletonAnalysis analyze_skeleton(const Skeleton& sk, const Motion& motion) {
  SkeletonAnalysis a;
  const int n = sk.joint_count();
  const Motion reference = motion.frame_count() > 0 ? motion : Motion::rest_pose(sk);
  const auto frames = sampled_positions(sk, reference, 200);
  const std::vector<Vec3>& p0 = frames.front();

  a.up = up_score(sk, p0, 2) > 1.5 * std::max(0.0, up_score(sk, p0, 1)) ? UpAxis::Z : UpAxis::Y;
  const int up = up_index(a.up);

  a.chains = find_chains(sk);
  for (int j = 0; j < n; ++j)
    if (sk.is_leaf(j) && j != 0) a.end_effectors.push_back(j);

  // h_j: bone lengths from the root down to j's parent (the root's and j's own offsets excluded).
  a.chain_length.assign(n, 0.0);
  std::vector<double> through(n, 0.0);  // including j's own bone
  for (int j = 1; j < n; ++j) {
    const int p = sk.parent(j);
    a.chain_length[j] = through[p];
    through[j] = through[p] + length(sk.rest_offset(j));
  }

  Vec3 lo = p0[0], hi = p0[0];
  for (const Vec3& q : p0)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  a.rest_extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double vertical_extent = hi[up] - lo[up];

  // Feet: leaves whose low point over the sampled frames comes within 10 % of the reference
  // pose's vertical extent from the ground (the lowest joint over the samples).
  double ground = 1e300;
  for (const auto& f : frames)
    for (const Vec3& q : f) ground = std::min(ground, q[up]);
  for (int e : a.end_effectors) {
    std::vector<double> h;
    for (const auto& f : frames) h.push_back(f[e][up]);
    std::sort(h.begin(), h.end());
    const double low = h[h.size() / 10];
    if (low - ground <= 0.1 * vertical_extent + 1e-9) a.feet.push_back(e);
  }

  // H = h(foot) + h(head): the longest foot chain plus the chain of the highest non-foot leaf.
  double h_foot = 0, h_head = 0, best_up = -1e300;
  for (int f : a.feet) h_foot = std::max(h_foot, a.chain_length[f]);
  for (int e : a.end_effectors) {
    if (std::find(a.feet.begin(), a.feet.end(), e) != a.feet.end()) continue;
    if (p0[e][up] > best_up) {
      best_up = p0[e][up];
      h_head = a.chain_length[e];
    }
  }
  a.height = h_foot + h_head;
  if (!(a.height > 0)) a.height = std::max(vertical_extent, a.rest_extent);
  if (!(a.height > 0)) a.height = 1.0;  // a single point: keep ratios finite

  // Units from the size a creature plausibly has: metres for 5 cm .. 3 m, else cm, else mm.
  const double size = std::max(a.height, vertical_extent);
  if (size < 3.0) {
    a.units_guess = "m";
    a.metres_per_unit = 1.0;
  } else if (size < 600.0) {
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
