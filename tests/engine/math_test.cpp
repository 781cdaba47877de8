// Rotation math against hand-built matrices: Euler orders, quaternion <-> matrix, 6D.
#include <doctest/doctest.h>

#include "engine/math.h"

using namespace p2m::engine;

static Mat3 axis_matrix(int axis, double deg) {
  const double c = std::cos(deg_to_rad(deg)), s = std::sin(deg_to_rad(deg));
  Mat3 m;
  if (axis == 0) m.m = {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
  if (axis == 1) m.m = {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
  if (axis == 2) m.m = {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
  return m;
}

static double max_diff(const Mat3& a, const Mat3& b) {
  double d = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) d = std::max(d, std::fabs(a[i][j] - b[i][j]));
  return d;
}

static const EulerOrder kOrders[] = {EulerOrder::XYZ, EulerOrder::XZY, EulerOrder::YXZ,
                                     EulerOrder::YZX, EulerOrder::ZXY, EulerOrder::ZYX};

TEST_CASE("from_euler_deg multiplies the listed axes left to right") {
  const std::array<double, 3> angles = {31, -47, 112};
  for (EulerOrder o : kOrders) {
    const auto ax = euler_axes(o);
    const Mat3 expected = axis_matrix(ax[0], angles[0]) * axis_matrix(ax[1], angles[1]) * axis_matrix(ax[2], angles[2]);
    CHECK_MESSAGE(max_diff(to_matrix(from_euler_deg(o, angles)), expected) < 1e-12, euler_order_name(o));
  }
}

TEST_CASE("to_euler_deg inverts from_euler_deg in all six orders, including gimbal lock") {
  const std::array<std::array<double, 3>, 5> cases = {{{10, 20, 30}, {-170, 80, 45}, {0, 90, 0}, {33, -90, 12}, {179, 1, -179}}};
  for (EulerOrder o : kOrders)
    for (const auto& a : cases) {
      const Mat3 r = to_matrix(from_euler_deg(o, a));
      const auto back = to_euler_deg(o, r);
      CHECK_MESSAGE(max_diff(to_matrix(from_euler_deg(o, back)), r) < 1e-9, euler_order_name(o));
    }
}

TEST_CASE("to_euler_deg_near keeps curves continuous across +-180") {
  const Quat q = from_euler_deg(EulerOrder::ZXY, {179.5, 10, 20});
  const auto e = to_euler_deg_near(EulerOrder::ZXY, q, {-179.0, 10, 20});
  CHECK(e[0] == doctest::Approx(-180.5).epsilon(1e-9));
  CHECK(e[1] == doctest::Approx(10).epsilon(1e-9));
}

TEST_CASE("quaternion and matrix agree on rotating a vector") {
  const Quat q = normalize(Quat{0.3, -0.5, 0.7, 0.2});
  const Vec3 v{1.5, -2, 0.25};
  const Vec3 a = rotate(q, v), b = to_matrix(q) * v;
  CHECK(length(a - b) < 1e-12);
  const Quat back = from_matrix(to_matrix(q));
  CHECK(angle_between_rad(back, q) < 1e-7);
}

TEST_CASE("6D round trip recovers the matrix and Gram-Schmidt repairs a perturbed pair") {
  const Quat q = from_euler_deg(EulerOrder::YXZ, {40, -25, 70});
  auto d = to_6d(q);
  CHECK(max_diff(matrix_from_6d(d), to_matrix(q)) < 1e-12);
  for (auto& x : d) x *= 3.0;  // scale does not matter
  for (int k = 0; k < 3; ++k) d[3 + k] += 0.5 * d[k];  // a non-orthogonal second row is projected away
  CHECK(max_diff(matrix_from_6d(d), to_matrix(q)) < 1e-12);
}

TEST_CASE("slerp halfway between identity and a 90 degree turn is a 45 degree turn") {
  const Quat a{}, b = axis_angle({0, 1, 0}, kPi / 2);
  const Quat h = slerp(a, b, 0.5);
  CHECK(rad_to_deg(angle_between_rad(a, h)) == doctest::Approx(45).epsilon(1e-9));
}
