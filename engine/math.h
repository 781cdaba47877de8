// Rotation math in double precision: vectors, quaternions, 3x3 matrices, Euler angles in all
// six orders and the 6D representation (first two matrix rows) used by the method.
#pragma once

#include <array>
#include <cmath>

namespace p2m::engine {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
inline Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3 operator*(double s, Vec3 a) { return a * s; }
inline Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
inline Vec3& operator+=(Vec3& a, Vec3 b) { return a = a + b; }
inline Vec3& operator-=(Vec3& a, Vec3 b) { return a = a - b; }
inline double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalize(Vec3 a) {
  const double n = length(a);
  return n > 0 ? a / n : Vec3{};
}
inline bool is_finite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

// Row-major 3x3; m[r][c]. Rotations act on column vectors: v' = M v.
struct Mat3 {
  std::array<std::array<double, 3>, 3> m{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  std::array<double, 3>& operator[](int r) { return m[r]; }
  const std::array<double, 3>& operator[](int r) const { return m[r]; }
};
Mat3 operator*(const Mat3& a, const Mat3& b);
Vec3 operator*(const Mat3& a, Vec3 v);
Mat3 transpose(const Mat3& a);

// Unit quaternion w + xi + yj + zk; rotates column vectors like the matching matrix.
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};
Quat operator*(Quat a, Quat b);
inline Quat conjugate(Quat q) { return {q.w, -q.x, -q.y, -q.z}; }
inline double dot(Quat a, Quat b) { return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z; }
Quat normalize(Quat q);
Vec3 rotate(Quat q, Vec3 v);
Quat axis_angle(Vec3 unit_axis, double angle_rad);
Mat3 to_matrix(Quat q);
Quat from_matrix(const Mat3& m);  // m must be a rotation; the result has w >= 0
// Splits a linear map into rotation and per-axis scale (no shear expected; the columns are
// re-orthonormalized so a slightly sheared matrix still yields a rotation; a mirror is kept in x).
void decompose_rotation_scale(const Mat3& a, Quat* rotation, Vec3* scale);
Quat slerp(Quat a, Quat b, double t);  // shortest path
double angle_between_rad(Quat a, Quat b);
inline bool is_finite(Quat q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

// Euler angles: order XYZ means R = Rx(a0) * Ry(a1) * Rz(a2), the BVH convention where the
// channels are listed in the order they multiply (intrinsic rotations, first listed outermost).
enum class EulerOrder { XYZ, XZY, YXZ, YZX, ZXY, ZYX };
std::array<int, 3> euler_axes(EulerOrder order);  // e.g. ZXY -> {2, 0, 1}
bool euler_order_from_axes(std::array<int, 3> axes, EulerOrder* order);
const char* euler_order_name(EulerOrder order);
Quat from_euler_deg(EulerOrder order, std::array<double, 3> angles_deg);
std::array<double, 3> to_euler_deg(EulerOrder order, const Mat3& rotation);
// The Euler triple of `q` closest to `previous_deg`, so exported curves stay continuous.
std::array<double, 3> to_euler_deg_near(EulerOrder order, Quat q, std::array<double, 3> previous_deg);

// 6D: the first two rows of the rotation matrix, r00 r01 r02 r10 r11 r12.
std::array<double, 6> to_6d(Quat q);
Mat3 matrix_from_6d(const std::array<double, 6>& d);  // Gram-Schmidt, rows b1 b2 b3

constexpr double kPi = 3.14159265358979323846;
inline double deg_to_rad(double d) { return d * (kPi / 180.0); }
inline double rad_to_deg(double r) { return r * (180.0 / kPi); }

}  // namespace p2m::engine
