// The analysis of one side, as named stages over the pooled frames of all its files:
//   samples -> up axis -> reference pose -> limb pairs -> body (hind, front, spine, head) ->
//   forward -> tail -> left/right -> front on ground -> overrides -> feet, lengths, height, units.
// Roles come from structure (mirror pairs of limbs, their place along the spine); the ground only
// decides the up axis and whether the front limbs are feet, and that by the median frame.
#include "engine/side_analysis.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "engine/kinematics.h"

namespace p2m::engine {

namespace {

// At most this many frames per side, split evenly over its files so that each file weighs the same.
constexpr int kSamplesPerSide = 400;
// A joint is on the ground in a frame when it lies within this share of that frame's vertical
// extent above the frame's lowest joint.
constexpr double kGroundBand = 0.15;
// Up axis, two tests over the pooled frames. The vote: a leaf comes back to the ground plane when
// its low point (this quantile of its heights over the frames) lies within kUpPlaneBand of the
// extent from the file's lowest point.
constexpr double kUpLowQuantile = 0.10;
constexpr double kUpPlaneBand = 0.10;
constexpr int kUpVoteMargin = 2;  // leaves more along one axis for the vote to decide
// Two chains hanging from one joint are mirror limbs when they have as many joints and their
// lengths differ by at most this share.
constexpr double kMirrorLengthTolerance = 0.25;
// A second pair hanging beside the hind legs at least this share of their length is legs too.
constexpr double kSecondLegShare = 0.5;
// The shortest limb: two joints (a bone to the limb's top and one more); single joints are helpers.
constexpr size_t kMinLimbJoints = 2;
// Forward points at the head when the head lies at least this share of the extent ahead of the
// body root; otherwise from the hind to the front feet, or the way the hind toes point.
constexpr double kHeadAheadShare = 0.2;
// Front limbs are feet when one of them is on the ground in at least this share of the frames.
constexpr double kFrontDownShare = 0.25;
// Fallback feet for a side without roles: leaves on the ground in at least this share of frames.
constexpr double kFallbackFootShare = 0.25;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// +1 for a left-side name ("LeftUpLeg", "Bip01_L_Thigh", "arm_joint_L__4_", "hand.l"), -1 for a
// right-side one, 0 when the name does not say.
int side_from_name(const std::string& name) {
  std::string n = lower(name);
  const auto colon = n.rfind(':');  // namespaced rigs: "mixamorig7:LeftArm"
  if (colon != std::string::npos) n = n.substr(colon + 1);
  const bool has_left = n.find("left") != std::string::npos, has_right = n.find("right") != std::string::npos;
  if (has_left != has_right) return has_left ? 1 : -1;
  int side = 0;  // a lone "l" or "r" token between separators (or at an end)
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

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

Vec3 horizontal(Vec3 v, int up) {
  v[up] = 0;
  return v;
}

// World positions of sampled frames of every file, and which file each came from.
struct Samples {
  std::vector<std::vector<Vec3>> frames;
  std::vector<int> file_of;
};

Samples pooled_samples(const std::vector<SideFile>& files) {
  Samples s;
  const int per_file = std::max(1, kSamplesPerSide / static_cast<int>(files.size()));
  for (size_t i = 0; i < files.size(); ++i) {
    const Skeleton& sk = *files[i].skeleton;
    const Motion rest = Motion::rest_pose(sk);
    const Motion& m = files[i].motion->frame_count() > 0 ? *files[i].motion : rest;
    const int n = m.frame_count();
    const int take = std::min(n, per_file);
    for (int k = 0; k < take; ++k) {
      s.frames.push_back(world_pose(sk, m, static_cast<int>(static_cast<long long>(k) * n / take)).positions);
      s.file_of.push_back(static_cast<int>(i));
    }
  }
  return s;
}

std::vector<Chain> find_chains(const Skeleton& sk) {
  std::vector<Chain> chains;
  for (int start = 0; start < sk.joint_count(); ++start) {
    if (start != 0 && sk.children(start).size() <= 1) continue;
    for (int child : sk.children(start)) {
      Chain c;
      c.start = start;
      for (int j = child;; j = sk.children(j)[0]) {
        c.joints.push_back(j);
        if (sk.children(j).size() != 1) break;
      }
      c.ends_at_leaf = sk.is_leaf(c.joints.back());
      chains.push_back(std::move(c));
    }
  }
  return chains;
}

// The working state of one analysis: the kept tree and the pooled frames.
struct Body {
  const Skeleton* sk = nullptr;
  std::vector<bool> kept;
  std::vector<std::vector<int>> kids;  // kept children
  Samples samples;
  std::vector<Vec3> ref;  // the reference pose: the sampled frame that stands tallest
  int up = 1;
  double extent = 1;      // vertical extent of the reference pose

  bool ancestor_or_self(int a, int b) const {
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
    for (int k : t) s += ref[k];
    return s / static_cast<double>(t.size());
  }
  // Follows single children down; stops at a leaf or a branching joint (toes, fingers, face).
  std::vector<int> walk(int j) const {
    std::vector<int> chain{j};
    while (kids[chain.back()].size() == 1) chain.push_back(kids[chain.back()][0]);
    return chain;
  }
  std::vector<int> path_down(int top, int end) const {  // top..end inclusive
    std::vector<int> p;
    for (int j = end; j != top; j = sk->parent(j)) p.push_back(j);
    p.push_back(top);
    std::reverse(p.begin(), p.end());
    return p;
  }
  double bones(const std::vector<int>& chain) const {  // rest lengths, the bone into chain[0] included
    double s = 0;
    for (int j : chain) s += length(sk->rest_offset(j));
    return s;
  }
  // Height above the frame's lowest kept joint, as a share of that frame's vertical extent.
  double ground_share(const std::vector<Vec3>& p, int j) const {
    double lo = 1e300, hi = -1e300;
    for (size_t k = 0; k < p.size(); ++k)
      if (kept[k]) {
        lo = std::min(lo, p[k][up]);
        hi = std::max(hi, p[k][up]);
      }
    return hi - lo > 0 ? (p[j][up] - lo) / (hi - lo) : 0;
  }
  // The low end of a limb: its last two joints and whatever hangs below (toes; an End Site may
  // point up, as on the elephant's toes).
  std::vector<int> limb_end_joints(const std::vector<int>& limb) const {
    std::vector<int> out = subtree(limb.back());
    if (limb.size() >= 2) out.push_back(limb[limb.size() - 2]);
    return out;
  }
  // Per frame, the lowest of the limbs' ends (as a share of the frame's extent); the quantile q of
  // that over the frames.
  double ground_share_quantile(const std::vector<std::vector<int>>& limbs, double q) const {
    std::vector<double> per_frame;
    for (const auto& p : samples.frames) {
      double low = 1e300;
      for (const auto& limb : limbs)
        for (int j : limb_end_joints(limb)) low = std::min(low, ground_share(p, j));
      per_frame.push_back(low);
    }
    return quantile(per_frame, q);
  }
};

std::string names_of(const Skeleton& sk, const std::vector<int>& joints, const char* sep = ", ") {
  std::string s;
  for (size_t i = 0; i < joints.size(); ++i) s += (i ? sep : "") + sk.name(joints[i]);
  return s;
}

// "LeftUpLeg>..>LeftFoot_End" for each chain of the body root and its branches, for refusals.
std::string chain_list(const Body& b, int root) {
  std::string s;
  for (int j : b.subtree(root)) {
    if (j != root && b.kids[j].size() <= 1) continue;
    for (int c : b.kids[j]) {
      const auto w = b.walk(c);
      s += (s.empty() ? "" : ", ") + b.sk->name(w.front()) + (w.size() > 1 ? ".." + b.sk->name(w.back()) : "");
    }
  }
  return s;
}

// Stage: the up axis. Feet come back to one plane along up; along a travel direction the leaves'
// low points spread with the trajectory. The stance: the body stands above its two
// lowest leaves with those two level (median over frames), for near-ties of the vote.
UpAxis find_up_axis(const Body& b) {
  const Skeleton& sk = *b.sk;
  // The stance test asks whether the body stands above its lowest leaves: the body is the first
  // branching joint, not a root node standing on the ground beside it (glTF armatures, the Fox's
  // _rootJoint as our retarget writes it).
  int body = 0;
  while (b.kids[body].size() == 1) body = b.kids[body][0];
  int count[3] = {0, 0, 0};
  double fallback[3] = {0, 0, 0};
  for (int axis : {1, 2}) {
    std::vector<double> lo_of_file, extents, scores;
    for (size_t f = 0; f < b.samples.frames.size(); ++f) {
      const auto& p = b.samples.frames[f];
      const int file = b.samples.file_of[f];
      if (file >= static_cast<int>(lo_of_file.size())) lo_of_file.resize(file + 1, 1e300);
      double lo = 1e300, hi = -1e300;
      std::vector<double> leaf_h;
      for (int j = 0; j < sk.joint_count(); ++j) {
        if (!b.kept[j]) continue;
        lo = std::min(lo, p[j][axis]);
        hi = std::max(hi, p[j][axis]);
        if (b.kids[j].empty() && j != 0) leaf_h.push_back(p[j][axis]);
      }
      lo_of_file[file] = std::min(lo_of_file[file], lo);
      extents.push_back(hi - lo);
      if (leaf_h.size() >= 2) {
        std::sort(leaf_h.begin(), leaf_h.end());
        scores.push_back(p[body][axis] - 0.5 * (leaf_h[0] + leaf_h[1]) -
                         2.0 * std::fabs(leaf_h[1] - leaf_h[0]));
      }
    }
    const double extent = quantile(extents, 0.5);
    for (int j = 1; j < sk.joint_count(); ++j) {
      if (!b.kept[j] || !b.kids[j].empty()) continue;
      std::vector<double> h;  // the leaf's end: the lower of the leaf and its parent
      for (size_t f = 0; f < b.samples.frames.size(); ++f) {
        const auto& p = b.samples.frames[f];
        h.push_back(std::min(p[j][axis], p[sk.parent(j)][axis]) - lo_of_file[b.samples.file_of[f]]);
      }
      if (quantile(h, kUpLowQuantile) <= kUpPlaneBand * extent) ++count[axis];
    }
    fallback[axis] = quantile(scores, 0.5);
  }
  // The vote decides when it is clear; a single pose (a sitting dog's one frame) can make it
  // close, and then the stance decides. The stance alone is fooled by a root leading its feet
  // along a horizontal axis, which is why it only breaks near-ties.
  if (std::abs(count[1] - count[2]) >= kUpVoteMargin) return count[2] > count[1] ? UpAxis::Z : UpAxis::Y;
  return fallback[2] > 1.5 * std::max(0.0, fallback[1]) ? UpAxis::Z : UpAxis::Y;
}

// Stage: the reference pose, the sampled frame whose body root stands highest above that frame's
// lowest joint (standing, not sitting or lying).
void choose_reference(Body* b, int root) {
  const auto vertical_range = [&](const std::vector<Vec3>& p) {
    double lo = 1e300, hi = -1e300;
    for (size_t k = 0; k < p.size(); ++k)
      if (b->kept[k]) lo = std::min(lo, p[k][b->up]), hi = std::max(hi, p[k][b->up]);
    return std::pair{lo, hi};
  };
  double best = -1e300;
  for (const auto& p : b->samples.frames) {
    const double stands = p[root][b->up] - vertical_range(p).first;
    if (stands > best) best = stands, b->ref = p;
  }
  const auto [lo, hi] = vertical_range(b->ref);
  b->extent = std::max(hi - lo, 1e-9);
}

struct LimbPair {
  int parent = 0;
  int a = 0, b = 0;    // tops of the two limbs
  double length = 0;   // the longer one's rest length
};

// Stage: mirror limbs. Among the kept children of a joint, two whose walks have as many joints
// (at least kMinLimbJoints) and lengths within kMirrorLengthTolerance, and whose names do not
// put them on one side, are a pair; the closest in length pair first.
std::vector<LimbPair> find_limb_pairs(const Body& b) {
  std::vector<LimbPair> pairs;
  for (int p = 0; p < b.sk->joint_count(); ++p) {
    if (!b.kept[p] || b.kids[p].size() < 2) continue;
    struct Candidate {
      double mismatch;
      int a, b;
    };
    std::vector<Candidate> cs;
    for (size_t i = 0; i < b.kids[p].size(); ++i)
      for (size_t k = i + 1; k < b.kids[p].size(); ++k) {
        const int x = b.kids[p][i], y = b.kids[p][k];
        const auto wx = b.walk(x), wy = b.walk(y);
        if (wx.size() != wy.size() || wx.size() < kMinLimbJoints) continue;
        const int sx = side_from_name(b.sk->name(x)), sy = side_from_name(b.sk->name(y));
        if (sx != 0 && sx == sy) continue;
        const double lx = b.bones(wx), ly = b.bones(wy);
        const double longer = std::max(lx, ly);
        if (!(longer > 0)) continue;
        const double mismatch = std::fabs(lx - ly) / longer;
        if (mismatch <= kMirrorLengthTolerance) cs.push_back({mismatch, x, y});
      }
    std::sort(cs.begin(), cs.end(), [](const Candidate& u, const Candidate& v) { return u.mismatch < v.mismatch; });
    std::set<int> used;
    for (const Candidate& c : cs) {
      if (used.count(c.a) || used.count(c.b)) continue;
      used.insert(c.a);
      used.insert(c.b);
      pairs.push_back({p, c.a, c.b, std::max(b.bones(b.walk(c.a)), b.bones(b.walk(c.b)))});
    }
  }
  return pairs;
}

}  // namespace

const char* role_name(Role role) {
  switch (role) {
    case Role::kSpine: return "spine";
    case Role::kHead: return "head";
    case Role::kFrontLeft: return "front-left";
    case Role::kFrontRight: return "front-right";
    case Role::kHindLeft: return "hind-left";
    case Role::kHindRight: return "hind-right";
    case Role::kTail: return "tail";
  }
  return "?";
}

bool role_from_name(const std::string& name, Role* out) {
  for (Role r : kAllRoles)
    if (name == role_name(r)) {
      *out = r;
      return true;
    }
  return false;
}

namespace {

// Stages from the limb pairs to the roles; returns the refusal when the body has none.
Status assign_roles(Body& b, int root, SideAnalysis* a) {
  const Skeleton& sk = *b.sk;
  const std::string& file = a->file;
  if (b.kids[root].empty()) {
    return Status::error(format_error(file, 0, "no pairing: the skeleton never branches", "a body with limbs",
                                      "a single chain of " + std::to_string(b.subtree(0).size()) + " joints (" +
                                          sk.name(0) + ".." + sk.name(b.walk(0).back()) + ")"));
  }
  const auto depth = [&](int j) {
    int d = 0;
    for (int k = j; k != root && k >= 0; k = sk.parent(k)) ++d;
    return d;
  };
  // Body pairs: mirror pairs not inside another pair's limbs (toes, fingers) under the body root.
  std::vector<LimbPair> all = find_limb_pairs(b), body;
  for (const LimbPair& p : all) {
    if (!b.ancestor_or_self(root, p.parent)) continue;
    bool inside = false;
    for (const LimbPair& q : all)
      inside |= &p != &q && (b.ancestor_or_self(q.a, p.parent) || b.ancestor_or_self(q.b, p.parent));
    if (!inside) body.push_back(p);
  }
  const auto limb_names = [&](const std::vector<LimbPair>& ps) {
    std::vector<int> tops;
    for (const LimbPair& p : ps) tops.insert(tops.end(), {p.a, p.b});
    return std::to_string(tops.size()) + " (" + names_of(sk, tops) + ")";
  };
  if (body.empty()) {
    return Status::error(format_error(file, 0, "no pairing: no pair of mirror limbs (legs)",
                                      "2 (biped) or 4 (quadruped) limbs in mirror pairs",
                                      "none among the chains " + chain_list(b, root)));
  }
  // Hind limbs: the pair nearest the body root. A second pair there about as long (more than
  // four legs: the crab) has no counterpart on a biped or a quadruped.
  std::sort(body.begin(), body.end(), [&](const LimbPair& x, const LimbPair& y) {
    return depth(x.parent) < depth(y.parent) || (depth(x.parent) == depth(y.parent) && x.length > y.length);
  });
  std::vector<LimbPair> at_hind;
  for (const LimbPair& p : body)
    if (p.parent == body.front().parent && p.length >= kSecondLegShare * body.front().length) at_hind.push_back(p);
  if (at_hind.size() > 1) {
    return Status::error(format_error(file, 0, "no pairing: the chains differ",
                                      "2 (biped) or 4 (quadruped) legs, one pair from each joint",
                                      limb_names(at_hind) + " limbs from " + sk.name(body.front().parent) +
                                          "; chains " + chain_list(b, root)));
  }
  const LimbPair hind = at_hind.front();
  const auto in_hind = [&](int j) { return b.ancestor_or_self(hind.a, j) || b.ancestor_or_self(hind.b, j); };
  // Front limbs: the next pair along the body, outside the hind limbs; the longest where several
  // hang from one joint (a clavicle pair beside helper joints).
  const LimbPair* front = nullptr;
  for (const LimbPair& p : body)
    if (&p != &hind && p.parent != hind.parent && !in_hind(p.parent) &&
        (!front || depth(p.parent) < depth(front->parent)))
      front = &p;
  for (const LimbPair& p : body)
    if (front && p.parent == front->parent && p.length > front->length) front = &p;
  if (front && !(b.ancestor_or_self(hind.parent, front->parent) || b.ancestor_or_self(front->parent, hind.parent))) {
    return Status::error(format_error(file, 0, "no pairing: the chains differ",
                                      "hind and front limbs along one spine",
                                      names_of(sk, {hind.a, hind.b}) + " and " + names_of(sk, {front->a, front->b}) +
                                          " on separate branches; chains " + chain_list(b, root)));
  }
  const auto is_limb_top = [&](int j) {
    return j == hind.a || j == hind.b || (front && (j == front->a || j == front->b));
  };

  // Spine: the body root's child leading to the chest (the front pair's joint); without front
  // limbs, the body root's biggest other subtree followed while it goes on in one or two ways.
  int chest = root;
  if (front) {
    chest = front->parent;
    a->spine = chest == root ? std::vector<int>{} : b.path_down(
        [&] {
          int c = chest;
          while (sk.parent(c) != root) c = sk.parent(c);
          return c;
        }(),
        chest);
  } else {
    int best = -1;
    size_t best_size = 0;
    for (int c : b.kids[root])
      if (!is_limb_top(c) && b.subtree(c).size() > best_size) best = c, best_size = b.subtree(c).size();
    for (int j = best; j >= 0;) {
      a->spine.push_back(j);
      std::vector<int> ch;
      for (int c : b.kids[j])
        if (!is_limb_top(c)) ch.push_back(c);
      if (ch.empty() || ch.size() >= 3) break;
      j = ch.size() == 1 || b.subtree(ch[0]).size() >= b.subtree(ch[1]).size() ? ch[0] : ch[1];
    }
    if (!a->spine.empty()) chest = a->spine.back();
  }
  if (!b.ancestor_or_self(hind.parent, chest) && hind.parent != root) {
    return Status::error(format_error(file, 0, "no pairing: the chains differ", "hind limbs on the spine",
                                      names_of(sk, {hind.a, hind.b}) + " off the spine; chains " + chain_list(b, root)));
  }
  const std::set<int> on_spine(a->spine.begin(), a->spine.end());
  // Head: the chest's remaining child that typically reaches highest (median over the frames).
  int head = -1;
  double head_top = -1e300;
  for (int c : b.kids[chest]) {
    if (is_limb_top(c) || on_spine.count(c)) continue;
    std::vector<double> tops;
    const auto sub = b.subtree(c);
    for (const auto& p : b.samples.frames) {
      double t = -1e300;
      for (int k : sub) t = std::max(t, p[k][b.up]);
      tops.push_back(t);
    }
    const double t = quantile(tops, 0.5);
    if (t > head_top) head_top = t, head = c;
  }
  if (head < 0 && !front && !a->spine.empty() && a->spine.back() != a->spine.front()) {
    head = a->spine.back();  // a body with no front limbs: the spine's far end is the head
    a->spine.pop_back();
  }
  if (head >= 0) a->limbs[Role::kHead] = b.walk(head);

  // Forward: toward the head when it lies well ahead; else from the hind to the front feet
  // (a quadruped with its head up); else the way the hind toes point (an upright biped).
  const Vec3 r0 = b.ref[root];
  Vec3 fwd = head >= 0 ? horizontal(b.ref[a->limbs[Role::kHead].back()] - r0, b.up) : Vec3{};
  if (length(fwd) < kHeadAheadShare * b.extent && front) {
    const Vec3 d = horizontal(b.centroid(front->a) + b.centroid(front->b) - b.centroid(hind.a) - b.centroid(hind.b), b.up);
    if (length(d) > 2 * kHeadAheadShare * b.extent) fwd = d;
  }
  if (length(fwd) < kHeadAheadShare * b.extent) {
    Vec3 toes{};
    for (int t : {hind.a, hind.b}) {
      const int e = b.walk(t).back();
      toes += horizontal(b.ref[e] - b.ref[sk.parent(e)], b.up);
    }
    if (length(toes) > 1e-6 * b.extent) fwd = toes;
  }
  if (length(fwd) > 0) a->forward = normalize(fwd);
  else a->forward = Vec3{};

  // Tail: a remaining child of the body root, or of the spine below the hind limbs, lying most
  // behind the body root. Structure, not height, decides: a drooping tail stays a tail.
  double most_back = 0;
  for (int j = hind.parent; j >= 0; j = j == root ? -1 : sk.parent(j)) {
    for (int c : b.kids[j]) {
      if (is_limb_top(c) || on_spine.count(c) || c == head || b.ancestor_or_self(c, chest)) continue;
      const double along = dot(b.centroid(c) - r0, a->forward);
      if (along < most_back) {
        most_back = along;
        a->limbs[Role::kTail] = b.walk(c);
      }
    }
  }

  // Left / right: the names when they say it plainly (one left, one right); else the side along
  // up x forward (a biped's forward from its rest pose is fragile: head over hips, feet turned).
  Vec3 up_vec{};
  up_vec[b.up] = 1;
  const Vec3 lateral = cross(up_vec, a->forward);
  const auto left_first = [&](int x, int y) {
    const auto vote = [&](int top) {
      int v = 0;
      for (int j : b.subtree(top)) v += side_from_name(sk.name(j));
      return v > 0 ? 1 : (v < 0 ? -1 : 0);
    };
    const int sx = vote(x), sy = vote(y);
    if (sx != 0 && sy == -sx) return sx > 0 ? std::pair{x, y} : std::pair{y, x};
    return dot(b.centroid(x) - r0, lateral) >= dot(b.centroid(y) - r0, lateral) ? std::pair{x, y} : std::pair{y, x};
  };
  const auto [hl, hr] = left_first(hind.a, hind.b);
  a->limbs[Role::kHindLeft] = b.walk(hl);
  a->limbs[Role::kHindRight] = b.walk(hr);
  if (front) {
    const auto [fl, fr] = left_first(front->a, front->b);
    a->limbs[Role::kFrontLeft] = b.walk(fl);
    a->limbs[Role::kFrontRight] = b.walk(fr);
    // Front on ground (a quadruped): a front paw is down in at least a quarter of the frames; a
    // gallop keeps paws up much of the time, a biped's hands never come down.
    a->front_on_ground = b.ground_share_quantile({a->limbs[Role::kFrontLeft], a->limbs[Role::kFrontRight]},
                                                 kFrontDownShare) <= kGroundBand;
  }
  return Status::ok();
}

// Stage: the user's overrides. A role's chain runs from the body (spine or body root) down to
// the named joint.
Status apply_overrides(const Body& b, int root, const SideOverrides& o, SideAnalysis* a) {
  for (const auto& [role, joint] : o.ee_map) {
    const int j = b.sk->find(joint);
    if (j < 0 || !b.kept[j] || !b.ancestor_or_self(root, j) || j == root || role == Role::kSpine) {
      return Status::error(format_error(a->file, 0, std::string("bad end-effector override for ") + role_name(role),
                                        "a kept, non-root joint below the root", joint));
    }
    const auto on_body = [&](int k) {
      return k == root || std::find(a->spine.begin(), a->spine.end(), k) != a->spine.end();
    };
    int top = j;
    while (!on_body(b.sk->parent(top))) top = b.sk->parent(top);
    a->limbs[role] = b.path_down(top, j);
  }
  return Status::ok();
}

// Stage: feet, chain lengths h, the height H and the units.
void measure(const Body& b, int root, const std::vector<SideFile>& files, SideAnalysis* a) {
  const Skeleton& sk = *b.sk;
  const int n = sk.joint_count();
  a->feet.clear();
  if (a->has_roles()) {
    a->feet = {a->limbs.at(Role::kHindLeft).back(), a->limbs.at(Role::kHindRight).back()};
    if (a->front_on_ground) {
      a->feet.push_back(a->limbs.at(Role::kFrontLeft).back());
      a->feet.push_back(a->limbs.at(Role::kFrontRight).back());
    }
  } else {
    // No roles: the leaves on the ground often enough (a quarter of the frames).
    for (int e : a->end_effectors) {
      if (!b.kept[e]) continue;
      int down = 0;
      for (const auto& p : b.samples.frames) down += b.ground_share(p, e) <= kGroundBand;
      if (down >= kFallbackFootShare * static_cast<double>(b.samples.frames.size())) a->feet.push_back(e);
    }
  }
  // h_j: bone lengths from the body root down to j's parent. A bone is the joint's offset or,
  // where position channels animate it (Truebones writes 6 channels on every joint, with header
  // offsets in other units), its typical animated length over the files.
  a->chain_length.assign(n, 0.0);
  std::vector<double> through(n, 0.0);
  for (int j : b.subtree(root)) {
    if (j == root) continue;
    double bone = length(sk.rest_offset(j));
    if (sk.has_position_channels(j)) {
      std::vector<double> lengths;
      for (const SideFile& f : files) {
        const int nf = f.motion->frame_count();
        const int step = std::max(1, nf / 100);
        for (int k = 0; k < nf; k += step) lengths.push_back(length(f.motion->translation(k, j)));
      }
      if (!lengths.empty()) bone = quantile(lengths, 0.5);
    }
    a->chain_length[j] = through[sk.parent(j)];
    through[j] = a->chain_length[j] + bone;
  }
  double h_foot = 0, h_head = 0;
  if (a->has_roles()) {
    h_foot = std::min(a->chain_length[a->feet[0]], a->chain_length[a->feet[1]]);
  } else if (!a->feet.empty()) {
    h_foot = 1e300;
    for (int f : a->feet) h_foot = std::min(h_foot, a->chain_length[f]);
  }
  if (a->limbs.count(Role::kHead)) {
    h_head = a->chain_length[a->limbs.at(Role::kHead).back()];
  } else {
    double best = -1e300;  // the non-foot leaf that typically stands highest
    for (int e : a->end_effectors) {
      if (!b.kept[e] || std::find(a->feet.begin(), a->feet.end(), e) != a->feet.end()) continue;
      std::vector<double> h;
      for (const auto& p : b.samples.frames) h.push_back(p[e][b.up]);
      const double t = quantile(h, 0.5);
      if (t > best) best = t, h_head = a->chain_length[e];
    }
  }
  Vec3 lo = b.ref[0], hi = b.ref[0];
  for (const Vec3& q : b.ref)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  a->rest_extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  a->height = h_foot + h_head;
  if (!(a->height > 0)) a->height = std::max(b.extent, a->rest_extent);
  if (!(a->height > 0)) a->height = 1.0;  // a single point: keep ratios finite
  // Units from the size a creature plausibly has: metres below 3 units, cm below 2500, else mm.
  const double size = std::max(a->height, b.extent);
  if (size < 3.0) a->units_guess = "m", a->metres_per_unit = 1.0;
  else if (size < 2500.0) a->units_guess = "cm", a->metres_per_unit = 0.01;
  else a->units_guess = "mm", a->metres_per_unit = 0.001;
}

std::string side_label(const std::vector<SideFile>& files) {
  std::set<std::string> distinct;
  for (const SideFile& f : files) distinct.insert(f.file);
  const std::string first = files.front().file;
  if (distinct.size() <= 1) return first;
  return first + " (and " + std::to_string(distinct.size() - 1) + " more file" + (distinct.size() > 2 ? "s" : "") +
         " of this skeleton)";
}

}  // namespace

Result<SideAnalysis> analyze_side(const std::vector<SideFile>& files, const SideOverrides& overrides) {
  if (files.empty()) return Status::error(format_error("analysis", 0, "no files for a side", "at least one", "none"));
  const Skeleton& sk = *files.front().skeleton;
  for (const SideFile& f : files) {
    const Skeleton& o = *f.skeleton;
    if (o.joint_count() != sk.joint_count() || o.names() != sk.names() || o.parents() != sk.parents())
      return Status::error(format_error(f.file, 0, "not the skeleton of " + files.front().file,
                                        std::to_string(sk.joint_count()) + " joints named as there",
                                        std::to_string(o.joint_count()) + " joints"));
  }
  SideAnalysis a;
  a.file = side_label(files);
  const int n = sk.joint_count();
  Body b;
  b.sk = &sk;
  b.kept.assign(n, true);
  for (const auto& d : overrides.drop_joints) {
    const int j = sk.find(d);
    if (j < 0) return Status::error(format_error(a.file, 0, "drop_joints names no joint", "a joint of " + a.file, d));
    if (j == 0) return Status::error(format_error(a.file, 0, "cannot drop the root", "a non-root joint", d));
    b.kept[j] = false;
  }
  b.kids.assign(n, {});
  for (int j = 1; j < n; ++j) {
    if (!b.kept[sk.parent(j)]) b.kept[j] = false;
    if (b.kept[j]) b.kids[sk.parent(j)].push_back(j);
  }
  a.kept = b.kept;
  a.chains = find_chains(sk);
  for (int j = 1; j < n; ++j)
    if (sk.is_leaf(j)) a.end_effectors.push_back(j);

  b.samples = pooled_samples(files);
  a.up = files.front().known_up ? *files.front().known_up : find_up_axis(b);
  b.up = up_index(a.up);
  int root = 0;
  while (b.kids[root].size() == 1) root = b.kids[root][0];
  a.body_root = root;
  choose_reference(&b, root);
  a.roles = assign_roles(b, root, &a);
  if (a.has_roles())
    if (auto s = apply_overrides(b, root, overrides, &a); !s) return s;
  if (!a.has_roles()) {
    a.spine.clear();
    a.limbs.clear();
    a.front_on_ground = false;
  }
  measure(b, root, files, &a);
  return a;
}

}  // namespace p2m::engine
