// Rotation math: matrix/quaternion conversions and Euler angles in the six Tait-Bryan orders.
#include "engine/math.h"

#include <algorithm>

namespace p2m::engine {

Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

Vec3 operator*(const Mat3& a, Vec3 v) {
  return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z, a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
          a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
}

Mat3 transpose(const Mat3& a) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
  return r;
}

Quat operator*(Quat a, Quat b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

Quat normalize(Quat q) {
  const double n = std::sqrt(dot(q, q));
  if (!(n > 0)) return Quat{};
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

Vec3 rotate(Quat q, Vec3 v) {
  // v' = v + 2w (u x v) + 2 u x (u x v), u the vector part.
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = cross(u, v) * 2.0;
  return v + t * q.w + cross(u, t);
}

Quat axis_angle(Vec3 a, double angle_rad) {
  const double s = std::sin(angle_rad / 2);
  return {std::cos(angle_rad / 2), a.x * s, a.y * s, a.z * s};
}

Mat3 to_matrix(Quat q) {
  const double w = q.w, x = q.x, y = q.y, z = q.z;
  Mat3 m;
  m[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
  m[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
  m[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
  return m;
}

Quat from_matrix(const Mat3& m) {
  // Shepperd's method: pick the largest diagonal term for numerical stability.
  const double tr = m[0][0] + m[1][1] + m[2][2];
  Quat q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2;
    q = {(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  } else if (m[1][1] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2;
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s};
  } else {
    const double s = std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2;
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s};
  }
  q = normalize(q);
  if (q.w < 0) q = {-q.w, -q.x, -q.y, -q.z};
  return q;
}

Quat slerp(Quat a, Quat b, double t) {
  double d = dot(a, b);
  if (d < 0) {
    b = {-b.w, -b.x, -b.y, -b.z};
    d = -d;
  }
  if (d > 0.9995) {  // nearly parallel: lerp avoids dividing by sin(theta) ~ 0
    return normalize({a.w + t * (b.w - a.w), a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
                      a.z + t * (b.z - a.z)});
  }
  const double th = std::acos(std::clamp(d, -1.0, 1.0));
  const double sa = std::sin((1 - t) * th) / std::sin(th), sb = std::sin(t * th) / std::sin(th);
  return {sa * a.w + sb * b.w, sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z};
}

double angle_between_rad(Quat a, Quat b) {
  const double d = std::min(1.0, std::fabs(dot(normalize(a), normalize(b))));
  return 2 * std::acos(d);
}

std::array<int, 3> euler_axes(EulerOrder order) {
  switch (order) {
    case EulerOrder::XYZ: return {0, 1, 2};
    case EulerOrder::XZY: return {0, 2, 1};
    case EulerOrder::YXZ: return {1, 0, 2};
    case EulerOrder::YZX: return {1, 2, 0};
    case EulerOrder::ZXY: return {2, 0, 1};
    case EulerOrder::ZYX: return {2, 1, 0};
  }
  return {0, 1, 2};
}

bool euler_order_from_axes(std::array<int, 3> axes, EulerOrder* order) {
  for (EulerOrder o : {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ, EulerOrder::YZX, EulerOrder::ZXY,
                       EulerOrder::ZYX}) {
    if (euler_axes(o) == axes) {
      *order = o;
      return true;
    }
  }
  return false;
}

const char* euler_order_name(EulerOrder order) {
  static const char* kNames[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  return kNames[static_cast<int>(order)];
}

static Quat axis_rotation(int axis, double angle_rad) {
  Vec3 a;
  a[axis] = 1;
  return axis_angle(a, angle_rad);
}

Quat from_euler_deg(EulerOrder order, std::array<double, 3> angles_deg) {
  const auto ax = euler_axes(order);
  return normalize(axis_rotation(ax[0], deg_to_rad(angles_deg[0])) *
                   axis_rotation(ax[1], deg_to_rad(angles_deg[1])) *
                   axis_rotation(ax[2], deg_to_rad(angles_deg[2])));
}

std::array<double, 3> to_euler_deg(EulerOrder order, const Mat3& r) {
  // R = Ri(a) Rj(b) Rk(c); parity s = +1 for the cyclic orders XYZ, YZX, ZXY.
  const auto ax = euler_axes(order);
  const int i = ax[0], j = ax[1], k = ax[2];
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sb = std::clamp(s * r[i][k], -1.0, 1.0);
  double a, b = std::asin(sb), c;
  if (std::fabs(sb) < 1 - 1e-12) {
    a = std::atan2(-s * r[j][k], r[k][k]);
    c = std::atan2(-s * r[i][j], r[i][i]);
  } else {  // gimbal lock: only a +/- c is defined; put it all in a
    a = std::atan2(s * r[k][j], r[j][j]);
    c = 0;
  }
  return {rad_to_deg(a), rad_to_deg(b), rad_to_deg(c)};
}

static double wrap_near(double angle, double target) {
  return angle + 360.0 * std::round((target - angle) / 360.0);
}

std::array<double, 3> to_euler_deg_near(EulerOrder order, Quat q, std::array<double, 3> prev) {
  const auto e = to_euler_deg(order, to_matrix(q));
  // The other triple describing the same rotation: (a + 180, 180 - b, c + 180).
  const std::array<double, 3> alt = {e[0] + 180, 180 - e[1], e[2] + 180};
  std::array<double, 3> best{};
  double best_d = 1e300;
  for (const auto& cand : {e, alt}) {
    std::array<double, 3> w;
    double d = 0;
    for (int t = 0; t < 3; ++t) {
      w[t] = wrap_near(cand[t], prev[t]);
      d += (w[t] - prev[t]) * (w[t] - prev[t]);
    }
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  return best;
}

std::array<double, 6> to_6d(Quat q) {
  const Mat3 m = to_matrix(q);
  return {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2]};
}

Mat3 matrix_from_6d(const std::array<double, 6>& d) {
  const Vec3 a1{d[0], d[1], d[2]}, a2{d[3], d[4], d[5]};
  const Vec3 b1 = normalize(a1);
  const Vec3 b2 = normalize(a2 - b1 * dot(b1, a2));
  const Vec3 b3 = cross(b1, b2);
  Mat3 m;
  m[0] = {b1.x, b1.y, b1.z};
  m[1] = {b2.x, b2.y, b2.z};
  m[2] = {b3.x, b3.y, b3.z};
  return m;
}

void decompose_rotation_scale(const Mat3& a, Quat* rotation, Vec3* scale) {
  Vec3 col[3];
  for (int c = 0; c < 3; ++c) col[c] = {a[0][c], a[1][c], a[2][c]};
  Vec3 s{length(col[0]), length(col[1]), length(col[2])};
  if (dot(cross(col[0], col[1]), col[2]) < 0) s.x = -s.x;  // a mirror: keep it in the x scale
  const Vec3 x = normalize(col[0] * (s.x < 0 ? -1.0 : 1.0));
  const Vec3 y = normalize(col[1] - x * dot(x, col[1]));
  const Vec3 z = cross(x, y);
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    r[i][0] = x[i];
    r[i][1] = y[i];
    r[i][2] = z[i];
  }
  *rotation = from_matrix(r);
  *scale = s;
}

}  // namespace p2m::engine
