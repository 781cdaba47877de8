// Validation of a SkeletonDesc into an immutable Skeleton.
#include "engine/skeleton.h"

#include <unordered_set>

namespace p2m::engine {

const char* channel_name(Channel c) {
  static const char* kNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
  return kNames[static_cast<int>(c)];
}

bool channel_from_name(const std::string& name, Channel* out) {
  for (int i = 0; i < 6; ++i) {
    const Channel c = static_cast<Channel>(i);
    // BVH in the wild writes both "Xrotation" and "XROTATION"; accept any case.
    const char* ref = channel_name(c);
    bool same = name.size() == 9;
    for (size_t k = 0; same && k < 9; ++k) same = std::tolower(static_cast<unsigned char>(name[k])) ==
                                                  std::tolower(static_cast<unsigned char>(ref[k]));
    if (same) {
      *out = c;
      return true;
    }
  }
  return false;
}

bool Skeleton::has_position_channels(int j) const {
  for (Channel c : d_.channels[j])
    if (is_position(c)) return true;
  return false;
}

int Skeleton::find(const std::string& name) const {
  for (int j = 0; j < joint_count(); ++j)
    if (d_.names[j] == name) return j;
  return -1;
}

Result<Skeleton> Skeleton::build(SkeletonDesc d, const std::string& source) {
  const size_t n = d.names.size();
  auto fail = [&](const std::string& what, const std::string& expected, const std::string& found) {
    return Result<Skeleton>(Status::error(format_error(source, 0, what, expected, found)));
  };
  if (n == 0) return fail("skeleton has no joints", "at least 1 joint", "0");
  if (n > static_cast<size_t>(kMaxJoints))
    return fail("too many joints", "at most " + std::to_string(kMaxJoints), std::to_string(n));
  if (d.rest_rotations.empty()) d.rest_rotations.assign(n, Quat{});
  if (d.channels.empty()) d.channels.assign(n, {});
  if (d.end_site.empty()) d.end_site.assign(n, false);
  if (d.parents.size() != n || d.rest_offsets.size() != n || d.rest_rotations.size() != n ||
      d.channels.size() != n || d.end_site.size() != n)
    return fail("skeleton arrays differ in length", std::to_string(n) + " entries each", "mismatch");
  if (d.parents[0] != -1) return fail("first joint is not the root", "parent -1", std::to_string(d.parents[0]));
  std::unordered_set<std::string> seen;
  for (size_t j = 0; j < n; ++j) {
    const std::string& nm = d.names[j];
    if (nm.empty()) return fail("joint " + std::to_string(j) + " has no name", "a name", "empty");
    if (!seen.insert(nm).second) return fail("duplicate joint name '" + nm + "'", "unique names", "'" + nm + "' twice");
    if (j > 0 && (d.parents[j] < 0 || d.parents[j] >= static_cast<int>(j)))
      return fail("joint '" + nm + "' has a bad parent", "a parent index in [0, " + std::to_string(j) + ")",
                  std::to_string(d.parents[j]));
    if (!is_finite(d.rest_offsets[j])) return fail("joint '" + nm + "' has a non-finite offset", "finite numbers", "NaN/Inf");
    if (!is_finite(d.rest_rotations[j])) return fail("joint '" + nm + "' has a non-finite rest rotation", "finite numbers", "NaN/Inf");
    d.rest_rotations[j] = normalize(d.rest_rotations[j]);
    if (d.channels[j].size() > 6)
      return fail("joint '" + nm + "' has too many channels", "at most 6", std::to_string(d.channels[j].size()));
    bool used[6] = {};
    for (Channel c : d.channels[j]) {
      if (used[static_cast<int>(c)])
        return fail("joint '" + nm + "' repeats channel " + channel_name(c), "each channel once", "a repeat");
      used[static_cast<int>(c)] = true;
    }
  }
  Skeleton s;
  s.children_.assign(n, {});
  for (size_t j = 1; j < n; ++j) s.children_[d.parents[j]].push_back(static_cast<int>(j));
  s.rotation_orders_.assign(n, EulerOrder::XYZ);
  for (size_t j = 0; j < n; ++j) {
    std::array<int, 3> axes{};
    int count = 0;
    for (Channel c : d.channels[j])
      if (!is_position(c) && count < 3) axes[count++] = channel_axis(c);
    if (count == 3) euler_order_from_axes(axes, &s.rotation_orders_[j]);
  }
  s.d_ = std::move(d);
  return s;
}

std::vector<unsigned char> joints_and_ancestors(const Skeleton& sk, const std::vector<int>& joints) {
  std::vector<unsigned char> out(static_cast<size_t>(sk.joint_count()), 0);
  for (int j : joints)
    for (int a = j; a >= 0 && !out[a]; a = sk.parent(a)) out[a] = 1;
  return out;
}

std::vector<unsigned char> joints_below(const Skeleton& sk, const std::vector<int>& joints) {
  const int n = sk.joint_count();
  std::vector<unsigned char> top(static_cast<size_t>(n), 0), out(static_cast<size_t>(n), 0);
  for (int j : joints) top[j] = 1;
  for (int j = 0; j < n; ++j)  // parents come first
    if (const int p = sk.parent(j); p >= 0 && (top[p] || out[p])) out[j] = 1;
  return out;
}

}  // namespace p2m::engine
