// Role finding for pairing: feet and limbs from the ground, the spine, chest and head from the
// structure, forward / left from the rest pose, then the tail and the user's overrides.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "engine/analysis.h"
#include "engine/kinematics.h"
#include "retarget/pairing_roles.h"

namespace p2m::retarget::detail {

using engine::Skeleton;
using engine::Vec3;

namespace {

struct Geometry {
  const Skeleton* sk = nullptr;
  std::vector<bool> kept;
  std::vector<std::vector<int>> kids;
  std::vector<Vec3> p0;  // reference pose world positions
  int up = 1;
  double extent = 0;
  bool ancestor_or_self(int a, int b) const {  // is a an ancestor of b (or b itself)?
    for (int j = b; j >= 0; j = sk->parent(j))
      if (j == a) return true;
    return false;
  }
  std::vector<int> subtree(int j) const {
    std::vector<int> out{j};
    for (size_t i = 0; i < out.size(); ++i)
      for (int c : kids[out[i]]) out.push_back(c);
    return out;
  }
  Vec3 centroid(int j) const {
    Vec3 s{};
    const auto t = subtree(j);
    for (int k : t) s += p0[k];
    return s / static_cast<double>(t.size());
  }
  double top_height(int j) const {
    double h = -1e300;
    for (int k : subtree(j)) h = std::max(h, p0[k][up]);
    return h;
  }
  // Follows single children down; stops at a leaf or at a branching joint, whose children (toes,
  // fingers, face joints) are not part of the chain.
  std::vector<int> walk(int j) const {
    std::vector<int> chain{j};
    while (kids[chain.back()].size() == 1) chain.push_back(kids[chain.back()][0]);
    return chain;
  }
  std::vector<int> path_down(int top, int end) const {  // top..end inclusive
    std::vector<int> up_path;
    for (int j = end; j != top; j = sk->parent(j)) up_path.push_back(j);
    up_path.push_back(top);
    std::reverse(up_path.begin(), up_path.end());
    return up_path;
  }
};

std::string names_of(const Skeleton& sk, const std::vector<int>& joints) {
  std::string s;
  for (size_t i = 0; i < joints.size(); ++i) s += (i ? ", " : "") + sk.name(joints[i]);
  return s;
}

Vec3 horizontal(Vec3 v, int up) {
  v[up] = 0;
  return v;
}

// Up is the axis along which the most leaves come back to one plane: a leaf counts when its low
// point over the sampled frames (10 % quantile) is within 10 % of the reference pose's extent
// along that axis from the lowest point. Feet return to the ground; along a travel direction
// the leaves' low points spread with the trajectory. A tie keeps the engine's guess, which a
// wide creature (the crab) fools with its root-above-the-two-lowest-leaves rule.
engine::UpAxis up_axis_of(const Skeleton& sk, const std::vector<std::vector<Vec3>>& samples,
                          engine::UpAxis guess) {
  int count[3] = {0, 0, 0};
  for (int axis : {1, 2}) {
    double lo = 1e300, ref_lo = 1e300, ref_hi = -1e300;
    for (const auto& f : samples)
      for (const Vec3& q : f) lo = std::min(lo, q[axis]);
    for (const Vec3& q : samples.front()) {
      ref_lo = std::min(ref_lo, q[axis]);
      ref_hi = std::max(ref_hi, q[axis]);
    }
    for (int j = 1; j < sk.joint_count(); ++j) {
      if (!sk.is_leaf(j)) continue;
      std::vector<double> h;  // the leaf's end: the lower of the leaf and its parent
      for (const auto& f : samples) h.push_back(std::min(f[j][axis], f[sk.parent(j)][axis]));
      std::sort(h.begin(), h.end());
      if (h[h.size() / 10] - lo <= 0.1 * (ref_hi - ref_lo)) ++count[axis];
    }
  }
  if (count[1] == count[2]) return guess;
  return count[1] > count[2] ? engine::UpAxis::Y : engine::UpAxis::Z;
}

// +1 for a left-side name ("LeftUpLeg", "Bip01_L_Thigh", "arm_joint_L__4_", "hand.l"), -1 for a
// right-side one, 0 when the name does not say.
int side_from_name(const std::string& name) {
  std::string n;
  for (char c : name) n += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto colon = n.rfind(':');  // namespaced rigs: "mixamorig7:LeftArm"
  if (colon != std::string::npos) n = n.substr(colon + 1);
  const bool has_left = n.find("left") != std::string::npos, has_right = n.find("right") != std::string::npos;
  if (has_left != has_right) return has_left ? 1 : -1;
  // A lone "l" or "r" token between separators (or at an end).
  int side = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    if (n[i] != 'l' && n[i] != 'r') continue;
    const bool start = i == 0 || !std::isalnum(static_cast<unsigned char>(n[i - 1]));
    const bool end = i + 1 == n.size() || !std::isalnum(static_cast<unsigned char>(n[i + 1]));
    if (!start || !end) continue;
    const int s = n[i] == 'l' ? 1 : -1;
    if (side != 0 && side != s) return 0;
    side = s;
  }
  return side;
}

}  // namespace

Result<SideRaw> analyse_side(const Skeleton& sk, const engine::Motion& motion, const SideOptions& opt,
                             const std::string& name) {
  const int n = sk.joint_count();
  Geometry g;
  g.sk = &sk;
  g.kept.assign(n, true);
  for (const auto& d : opt.drop_joints) {
    const int j = sk.find(d);
    if (j < 0) return Status::error(format_error(name, 0, "drop_joints names no joint", "a joint of " + name, d));
    if (j == 0) return Status::error(format_error(name, 0, "cannot drop the root", "a non-root joint", d));
    g.kept[j] = false;
  }
  g.kids.assign(n, {});
  for (int j = 1; j < n; ++j) {
    if (!g.kept[sk.parent(j)]) g.kept[j] = false;
    if (g.kept[j]) g.kids[sk.parent(j)].push_back(j);
  }
  const engine::Motion ref = motion.frame_count() > 0 ? motion : engine::Motion::rest_pose(sk);
  g.p0 = engine::world_pose(sk, ref, 0).positions;
  const int step = std::max(1, ref.frame_count() / 100);
  std::vector<std::vector<Vec3>> samples;
  for (int f = 0; f < ref.frame_count(); f += step) samples.push_back(engine::world_pose(sk, ref, f).positions);
  SideRaw raw;
  raw.up = up_axis_of(sk, samples, engine::analyze_skeleton(sk, motion).up);
  g.up = engine::up_index(raw.up);

  int root = 0;
  while (g.kids[root].size() == 1) root = g.kids[root][0];
  if (g.kids[root].empty()) {
    return Status::error(format_error(name, 0, "no pairing: the skeleton never branches", "a body with limbs",
                                      "a single chain of " + std::to_string(n) + " joints"));
  }
  raw.root = root;

  // Feet: kept leaves whose end (the leaf or its parent: an End Site may point up, as on the
  // elephant's toes) has its low point over the clip (10 % quantile of sampled frames) within
  // 15 % of the reference pose's vertical extent from the ground. Limbs then must come in pairs.
  std::vector<std::vector<double>> heights(n);
  double ground = 1e300, lo = 1e300, hi = -1e300;
  for (const auto& p : samples) {
    for (int j = 0; j < n; ++j) {
      if (!g.kept[j]) continue;
      heights[j].push_back(p[j][g.up]);
      ground = std::min(ground, p[j][g.up]);
    }
  }
  for (int j = 0; j < n; ++j)
    if (g.kept[j]) {
      lo = std::min(lo, g.p0[j][g.up]);
      hi = std::max(hi, g.p0[j][g.up]);
    }
  g.extent = std::max(hi - lo, 1e-9);
  std::vector<bool> foot(n, false);
  std::vector<int> non_foot_leaves(n, 0);
  for (int j = n - 1; j >= 0; --j) {
    if (!g.kept[j] || !g.ancestor_or_self(root, j)) continue;
    if (g.kids[j].empty()) {
      double low = 1e300;
      for (int k : {j, sk.parent(j)}) {
        auto h = heights[k];
        std::sort(h.begin(), h.end());
        low = std::min(low, h[h.size() / 10]);
      }
      foot[j] = low - ground <= 0.15 * g.extent;
      if (!foot[j]) non_foot_leaves[j] = 1;
    }
    if (j != root) non_foot_leaves[sk.parent(j)] += non_foot_leaves[j];
  }
  // Group feet into limbs: climb while the parent's subtree holds only feet (toes share a limb).
  std::map<int, std::vector<int>> limb_feet;  // limb top -> its foot leaves
  for (int j = 0; j < n; ++j) {
    if (!foot[j]) continue;
    int top = j;
    while (sk.parent(top) != root && non_foot_leaves[sk.parent(top)] == 0) top = sk.parent(top);
    limb_feet[top].push_back(j);
  }
  // A limb has a mirror partner hanging from the same joint; a lone low chain (the elephant's
  // trunk, a long tail) is no limb.
  std::map<int, int> limbs_at;
  for (const auto& [top, fs] : limb_feet) ++limbs_at[sk.parent(top)];
  std::vector<int> tops;
  for (const auto& [top, fs] : limb_feet)
    if (limbs_at[sk.parent(top)] >= 2) tops.push_back(top);
  if (tops.size() != 2 && tops.size() != 4) {
    return Status::error(format_error(name, 0, "no pairing: the chains differ",
                                      "2 (biped) or 4 (quadruped) limbs reaching the ground",
                                      std::to_string(tops.size()) + " (" + names_of(sk, tops) + ")"));
  }
  const auto limb_end = [&](int top) {  // the lowest common ancestor of the limb's feet
    const auto& fs = limb_feet[top];
    int a = fs[0];
    for (size_t i = 1; i < fs.size(); ++i)
      while (!g.ancestor_or_self(a, fs[i])) a = sk.parent(a);
    return a;
  };
  const auto depth = [&](int j) {
    int d = 0;
    for (int k = sk.parent(j); k != root && k >= 0; k = sk.parent(k)) ++d;
    return d;
  };
  std::sort(tops.begin(), tops.end(), [&](int a, int b) { return depth(a) < depth(b) || (depth(a) == depth(b) && a < b); });
  const std::vector<int> hind = {tops[0], tops[1]};
  std::vector<int> front;
  if (tops.size() == 4) front = {tops[2], tops[3]};
  raw.front_on_ground = !front.empty();
  const auto is_hind_top = [&](int j) { return j == hind[0] || j == hind[1]; };

  // The spine: the root's child that carries the hind limbs (legs on the spine), else the front
  // limbs, else the biggest subtree.
  int spine_child = -1;
  std::vector<int> others;
  for (int c : g.kids[root])
    if (!is_hind_top(c)) others.push_back(c);
  for (int c : others)
    if (g.ancestor_or_self(c, hind[0]) || (!front.empty() && g.ancestor_or_self(c, front[0]))) spine_child = c;
  if (spine_child < 0 && !others.empty()) {
    spine_child = *std::max_element(others.begin(), others.end(), [&](int a, int b) {
      return g.subtree(a).size() < g.subtree(b).size();
    });
  }
  int head_child = -1;
  std::vector<int> arms;
  if (spine_child >= 0) {
    int chest = -1;
    if (!front.empty()) {
      chest = sk.parent(front[0]);
      while (!g.ancestor_or_self(chest, front[1])) chest = sk.parent(chest);
      if (!g.ancestor_or_self(spine_child, chest)) {
        return Status::error(format_error(name, 0, "no pairing: the chains differ",
                                          "front limbs hanging from the spine", names_of(sk, front)));
      }
      raw.spine = g.path_down(spine_child, chest);
    } else {
      int j = spine_child;
      raw.spine.push_back(j);
      while (true) {
        std::vector<int> ch;
        for (int c : g.kids[j])
          if (!is_hind_top(c)) ch.push_back(c);
        if (ch.size() >= 3 || ch.empty()) break;
        // One way on (or two, of which the bigger goes on): still the spine.
        j = ch.size() == 1 ? ch[0]
                           : (g.subtree(ch[0]).size() >= g.subtree(ch[1]).size() ? ch[0] : ch[1]);
        raw.spine.push_back(j);
      }
      chest = j;
      std::vector<int> ch;
      for (int c : g.kids[chest])
        if (!is_hind_top(c)) ch.push_back(c);
      if (ch.size() >= 3) {
        // Head: the child reaching highest; arms: the two others lying farthest apart.
        head_child = *std::max_element(ch.begin(), ch.end(),
                                       [&](int a, int b) { return g.top_height(a) < g.top_height(b); });
        double best = -1;
        for (int a : ch)
          for (int b : ch)
            if (a < b && a != head_child && b != head_child) {
              const double d = engine::length(g.centroid(a) - g.centroid(b));
              if (d > best) {
                best = d;
                arms = {a, b};
              }
            }
      }
    }
    if (!front.empty()) {
      const int chest_joint = raw.spine.back();
      double best = -1e300;
      for (int c : g.kids[chest_joint]) {
        if (c == front[0] || c == front[1] || is_hind_top(c)) continue;
        if (g.top_height(c) > best) {
          best = g.top_height(c);
          head_child = c;
        }
      }
      arms = front;
    }
  }
  std::vector<int> head_chain;
  if (head_child >= 0) head_chain = g.walk(head_child);

  // Axes: forward from the root toward the head when the head lies well ahead (quadrupeds,
  // birds); else from the hind toward the front feet (a quadruped with its head up); else the
  // way the feet point (upright bipeds: the head stands above the hips).
  const Vec3 r0 = g.p0[root];
  const Vec3 to_head = head_chain.empty() ? Vec3{} : horizontal(g.p0[head_chain.back()] - r0, g.up);
  Vec3 fwd = to_head;
  if (engine::length(fwd) < 0.2 * g.extent) {
    if (raw.front_on_ground) {
      fwd = horizontal(g.centroid(front[0]) + g.centroid(front[1]) - g.centroid(hind[0]) - g.centroid(hind[1]), g.up);
    } else {
      Vec3 toes{};
      for (int t : hind) {
        const int e = limb_end(t);
        toes += horizontal(g.p0[e] - g.p0[sk.parent(e)], g.up);
      }
      if (engine::length(toes) > 1e-6 * g.extent) fwd = toes;
    }
  }
  fwd = engine::normalize(fwd);
  Vec3 up_vec{};
  up_vec[g.up] = 1;
  const Vec3 lateral = engine::cross(up_vec, fwd);  // the creature's left
  // Left / right: when the two chains' names say it plainly (one left, one right), the names
  // win: a biped's forward from its rest pose is fragile (head over the hips, feet turned).
  // Otherwise the side along up x forward.
  const auto left_first = [&](std::vector<int> pair) {
    const auto side_of = [&](int top) {  // the names of the whole limb vote ("RHipJoint > RightUpLeg")
      int votes = 0;
      for (int j : g.subtree(top)) votes += side_from_name(sk.name(j));
      return votes > 0 ? 1 : (votes < 0 ? -1 : 0);
    };
    const int s0 = side_of(pair[0]), s1 = side_of(pair[1]);
    if (s0 != 0 && s1 == -s0) {
      if (s0 < 0) std::swap(pair[0], pair[1]);
      return pair;
    }
    if (engine::dot(g.centroid(pair[0]) - r0, lateral) < engine::dot(g.centroid(pair[1]) - r0, lateral))
      std::swap(pair[0], pair[1]);
    return pair;
  };
  const auto h2 = left_first(hind);
  raw.limbs[Role::kHindLeft] = g.path_down(h2[0], limb_end(h2[0]));
  raw.limbs[Role::kHindRight] = g.path_down(h2[1], limb_end(h2[1]));
  if (!arms.empty()) {
    const auto a2 = left_first(arms);
    for (int k = 0; k < 2; ++k) {
      const Role role = k == 0 ? Role::kFrontLeft : Role::kFrontRight;
      raw.limbs[role] = raw.front_on_ground ? g.path_down(a2[k], limb_end(a2[k])) : g.walk(a2[k]);
    }
  }
  if (!head_chain.empty()) raw.limbs[Role::kHead] = head_chain;
  // Tail: the root's remaining child lying most behind the root.
  double most_back = 0;
  for (int c : others) {
    if (c == spine_child) continue;
    const double along = engine::dot(g.centroid(c) - r0, fwd);
    if (along < most_back) {
      most_back = along;
      raw.limbs[Role::kTail] = g.walk(c);
    }
  }
  // User overrides: the role's chain runs from the body (spine or root) down to the named joint.
  for (const auto& [role, joint] : opt.ee_map) {
    const int j = sk.find(joint);
    if (j < 0 || !g.kept[j] || !g.ancestor_or_self(root, j) || j == root || role == Role::kSpine) {
      return Status::error(format_error(name, 0, std::string("bad end-effector override for ") + role_name(role),
                                        "a kept, non-root joint below the root", joint));
    }
    int top = j;
    const auto on_body = [&](int k) {
      return k == root || std::find(raw.spine.begin(), raw.spine.end(), k) != raw.spine.end();
    };
    while (!on_body(sk.parent(top))) top = sk.parent(top);
    raw.limbs[role] = g.path_down(top, j);
  }
  return raw;
}


}  // namespace p2m::retarget::detail
