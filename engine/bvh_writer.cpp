// BVH writer: plans a channel layout per joint that can express its motion, then prints the
// hierarchy and one row of Euler angles / positions per frame.
#include "engine/bvh_writer.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unordered_set>

#include "engine/atomic_file.h"

namespace p2m::engine {
namespace {

// How one joint is written.
struct JointPlan {
  bool end_site = false;          // written as `End Site` (no channels)
  std::vector<Channel> layout;    // channels in file order
  EulerOrder full_order{};        // the three-axis order the angles are decomposed in
  std::array<int, 3> rot_slot{};  // for the k-th rotation channel: its index in full_order
  int rotations = 0;
};

constexpr double kRotationTolerance = 1e-7;  // quaternion distance ~ half the angle in radians

double quat_distance(Quat a, Quat b) {
  const double d1 = std::sqrt(
      dot(Quat{a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z}, Quat{a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z}));
  const double d2 = std::sqrt(
      dot(Quat{a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z}, Quat{a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z}));
  return std::min(d1, d2);
}

// Fills full_order / rot_slot from the rotation channels of plan.layout (none or three).
void derive_order(JointPlan* plan) {
  std::array<int, 3> axes{};
  int n = 0;
  bool used[3] = {};
  for (Channel c : plan->layout)
    if (!is_position(c)) {
      axes[n++] = channel_axis(c);
      used[channel_axis(c)] = true;
    }
  plan->rotations = n;
  for (int k = 0; k < n; ++k) plan->rot_slot[k] = k;
  int m = n;
  for (int a = 0; a < 3; ++a)
    if (!used[a]) axes[m++] = a;
  euler_order_from_axes(axes, &plan->full_order);
}

bool rotates_in_some_frame(const Motion& motion, int j) {
  for (int f = 0; f < motion.frame_count(); ++f)
    if (quat_distance(motion.rotation(f, j), Quat{}) > kRotationTolerance) return true;
  return false;
}

// Position and rotation channels come as complete triples: Blender's importer reads a missing
// position component as 0 (not the offset) and fails outright on one or two rotation channels.
std::vector<JointPlan> plan_joints(const Skeleton& sk, const Motion& mo) {
  const int n = sk.joint_count();
  double scale = 1.0;
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 3; ++a) scale = std::max(scale, std::fabs(sk.rest_offset(j)[a]));
  const double tol = 1e-9 * scale;
  static constexpr Channel kPos[3] = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
  static constexpr Channel kRotZXY[3] = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};

  std::vector<JointPlan> plans(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) {
    JointPlan& p = plans[j];
    p.end_site = j > 0 && sk.is_end_site(j) && sk.is_leaf(j);
    if (p.end_site) continue;
    bool moves = false;  // the translation leaves the rest offset in some frame
    for (int f = 0; f < mo.frame_count() && !moves; ++f) {
      const Vec3 t = mo.translation(f, j), o = sk.rest_offset(j);
      for (int a = 0; a < 3; ++a) moves = moves || std::fabs(t[a] - o[a]) > tol;
    }
    const auto& src = sk.channels(j);
    if (src.empty()) {  // no layout of its own (glTF): the defaults
      if (j == 0 || moves) p.layout.assign(kPos, kPos + 3);
      p.layout.insert(p.layout.end(), kRotZXY, kRotZXY + 3);
      derive_order(&p);
      continue;
    }
    bool has[6] = {};
    int positions = 0, rotations = 0;
    for (Channel c : src) {
      has[static_cast<int>(c)] = true;
      (is_position(c) ? positions : rotations) += 1;
    }
    const bool need_pos = positions == 0 && moves;
    const bool need_rot = rotations == 0 && rotates_in_some_frame(mo, j);
    if ((positions == 0 || positions == 3) && (rotations == 0 || rotations == 3) && !need_pos && !need_rot) {
      p.layout = src;  // the file's own layout, as it was
    } else {
      // Present channels keep their order; missing axes follow, positions before rotations.
      for (Channel c : src)
        if (is_position(c)) p.layout.push_back(c);
      if (positions > 0 || need_pos)
        for (int a = 0; a < 3; ++a)
          if (!has[a]) p.layout.push_back(kPos[a]);
      for (Channel c : src)
        if (!is_position(c)) p.layout.push_back(c);
      if (rotations > 0) {
        for (int a = 0; a < 3; ++a)
          if (!has[3 + a]) p.layout.push_back(static_cast<Channel>(3 + a));
      } else if (need_rot) {
        p.layout.insert(p.layout.end(), kRotZXY, kRotZXY + 3);
      }
    }
    derive_order(&p);
  }
  return plans;
}

// Names the reader will give back unchanged.
std::vector<std::string> safe_names(const Skeleton& sk) {
  std::vector<std::string> out;
  std::unordered_set<std::string> taken;
  for (int j = 0; j < sk.joint_count(); ++j) {
    std::string s = sk.name(j);
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
    const auto first = s.find_first_not_of(' ');
    s = first == std::string::npos ? std::string() : s.substr(first, s.find_last_not_of(' ') - first + 1);
    if (!s.empty() && s.back() == '{') s.back() = '_';
    if (s.empty()) s = "joint_" + std::to_string(j);
    while (taken.count(s)) s += "_" + std::to_string(j);
    taken.insert(s);
    out.push_back(std::move(s));
  }
  return out;
}

void append_number(std::string* out, double v, int digits = 9) {
  if (v == 0) v = 0;  // no "-0"
  char buf[40];
  const auto r = digits > 0 ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits)
                            : std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

void write_joint(const Skeleton& sk, const std::vector<JointPlan>& plans, const std::vector<std::string>& names, int j,
                 int depth, std::string* out, std::vector<int>* order) {
  const std::string ind(static_cast<size_t>(depth), '\t');
  const JointPlan& p = plans[j];
  if (p.end_site) {
    *out += ind + "End Site\n" + ind + "{\n";
  } else {
    order->push_back(j);
    *out += ind + (depth == 0 ? "ROOT " : "JOINT ") + names[j] + "\n" + ind + "{\n";
  }
  *out += ind + "\tOFFSET";
  for (int a = 0; a < 3; ++a) {
    *out += ' ';
    append_number(out, sk.rest_offset(j)[a]);
  }
  *out += '\n';
  if (!p.end_site) {
    *out += ind + "\tCHANNELS " + std::to_string(p.layout.size());
    for (Channel c : p.layout) *out += std::string(" ") + channel_name(c);
    *out += '\n';
    for (int c : sk.children(j)) write_joint(sk, plans, names, c, depth + 1, out, order);
  }
  *out += ind + "}\n";
}

}  // namespace

std::string write_bvh_string(const Skeleton& sk, const Motion& mo) {
  const auto plans = plan_joints(sk, mo);
  const auto names = safe_names(sk);
  std::string out = "HIERARCHY\n";
  std::vector<int> order;  // joints with channels, in the order their values appear in a row
  write_joint(sk, plans, names, 0, 0, &out, &order);
  out += "MOTION\nFrames: " + std::to_string(mo.frame_count()) + "\nFrame Time: ";
  append_number(&out, mo.frame_time_s(), 0);
  out += '\n';

  std::vector<std::array<double, 3>> prev(static_cast<size_t>(sk.joint_count()), std::array<double, 3>{});
  for (int f = 0; f < mo.frame_count(); ++f) {
    bool first = true;
    for (int j : order) {
      const JointPlan& p = plans[j];
      std::array<double, 3> angles{};
      if (p.rotations > 0) angles = prev[j] = to_euler_deg_near(p.full_order, mo.rotation(f, j), prev[j]);
      const Vec3 t = mo.translation(f, j);
      int k = 0;
      for (Channel c : p.layout) {
        if (!first) out += ' ';
        first = false;
        append_number(&out, is_position(c) ? t[channel_axis(c)] : angles[p.rot_slot[k++]]);
      }
    }
    out += '\n';
  }
  return out;
}

Status write_bvh_file(const std::string& path, const Skeleton& sk, const Motion& mo) {
  return write_file_atomically(path, write_bvh_string(sk, mo));
}

}  // namespace p2m::engine
