// The rigid projection of Eq. (9)-(11) in 3D and the rotation it rests on (bodies/rotation.hpp).
//
// Theory. With the centre r_c the mean of the weighted members, the projection u_j <- U + omega x s_j with
// U = sum w u / sum w and omega = I^-1 L, L = sum w s x u, I = sum w (|s|^2 1 - s s^T), keeps the linear
// momentum sum w u and the angular momentum L: sum w s x (omega x s) = I omega = L. It is exact on rigid
// fields and idempotent. A quaternion rotation keeps lengths and composes as the product; turning by a
// constant spin omega for n steps of dt is the rotation by |omega| n dt about omega / |omega|.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "isph/bodies/rigid_body.hpp"
#include "isph/particles/layout.hpp"
#include "support.hpp"

namespace isph {
namespace {

constexpr double kTol = 1e-12;

// The solid particles of an ellipsoid carved from the 3D lattice (d/dx = 10) off the box's centre, with
// the centre at the mean of its members, as Simulation sets it up; fluid particles kept.
struct Ellipsoid {
  Ellipsoid() {
    test::CarvedBody c = test::carved_ellipsoid({0.5, 0.35, 0.25}, {1.03, 0.97, 1.01}, 10.0, {1.0, 2.0, 0.5, 0.7});
    particles = std::move(c.particles);
    body = std::move(c.body);
  }
  Vec3 offset(std::int32_t j) const { return particles.position[j] - body.state.centre; }

  ParticleSet<3> particles;
  RigidBody<3> body;
};

std::vector<Vec3> random_velocities(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> d(0.0, 1.0);
  std::vector<Vec3> u(n);
  for (auto& v : u) v = {d(gen), d(gen), d(gen)};
  return u;
}

Vec3 momentum(const Ellipsoid& e, const std::vector<Vec3>& u) {
  Vec3 sum;
  for (auto j : e.body.members) sum += u[j];
  return sum;
}
Vec3 angular_momentum(const Ellipsoid& e, const std::vector<Vec3>& u) {
  Vec3 sum;
  for (auto j : e.body.members) sum += cross(e.offset(j), u[j]);
  return sum;
}
void expect_near(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(RigidBody3d, RecoversARigidMotionExactly) {
  Ellipsoid e;
  ASSERT_GT(e.body.members.size(), 150u);  // 4/3 pi abc / dx^3 = 183
  const RigidMotion<3> m{{0.3, -1.2, 0.7}, {2.0, -0.5, 1.5}};
  std::vector<Vec3> u(e.particles.size());
  assign_rigid(e.body, e.particles, m, u);
  const RigidMotion<3> r = reduce_to_rigid(e.body, e.particles, u, RigidWeights::uniform);
  expect_near(r.U, m.U, kTol);
  expect_near(r.omega, m.omega, kTol);
}

TEST(RigidBody3d, ProjectionKeepsMomentumAndAngularMomentumAndIsIdempotent) {
  Ellipsoid e;
  std::vector<Vec3> u = random_velocities(e.particles.size(), 7);
  const std::vector<Vec3> before = u;
  const Vec3 p0 = momentum(e, u), l0 = angular_momentum(e, u);
  const RigidMotion<3> m = project_rigid(e.body, e.particles, u, RigidWeights::uniform);
  const double scale = std::sqrt(static_cast<double>(e.body.members.size()));
  expect_near(momentum(e, u), p0, kTol * scale * 10);
  expect_near(angular_momentum(e, u), l0, kTol * scale * 10);
  // the spin is not the 2D one: the tensor is not diagonal for a turned ellipsoid
  EXPECT_GT(norm(m.omega), 0.0);
  std::vector<Vec3> again = u;
  project_rigid(e.body, e.particles, again, RigidWeights::uniform);
  for (auto j : e.body.members) expect_near(again[j], u[j], kTol);
  for (std::size_t i = 0; i < u.size(); ++i)  // fluid particles untouched
    if (!e.particles.is_solid(i)) {
      EXPECT_EQ(norm(u[i] - before[i]), 0.0);
    }
}

TEST(Rotation3d, QuaternionsRotateAndCompose) {
  const Vec3 axis = (1.0 / std::sqrt(14.0)) * Vec3{1.0, 2.0, 3.0};
  const Quaternion q = Quaternion::about(axis, 0.8), r = Quaternion::about({0.0, 0.0, 1.0}, std::numbers::pi / 2);
  const Vec3 s{0.3, -0.4, 1.1};
  EXPECT_NEAR(norm(rotate(s, q)), norm(s), kTol);
  expect_near(rotate(axis, q), axis, kTol);  // the axis stays
  expect_near(rotate({1.0, 0.0, 0.0}, r), {0.0, 1.0, 0.0}, kTol);  // right-handed about z
  expect_near(rotate(rotate(s, q), r), rotate(s, r * q), kTol);
  expect_near(to_body(to_world(s, q), q), s, kTol);
}

TEST(Rotation3d, TurningAtAConstantSpinIsTheRotationByItsAngle) {
  const Vec3 omega{0.4, -1.0, 0.7};
  const double dt = 0.01;
  const int steps = 250;
  Quaternion q;
  for (int n = 0; n < steps; ++n) q = turned(q, omega, omega, dt);
  const Quaternion exact = Quaternion::about((1.0 / norm(omega)) * omega, norm(omega) * steps * dt);
  const Vec3 s{1.0, 0.2, -0.5};
  expect_near(rotate(s, q), rotate(s, exact), 1e-12);
}

TEST(RigidBody3d, PlacementFollowsTheOrientation) {
  Ellipsoid e;
  std::vector<Vec3> start = e.particles.position;
  RigidBody<3> body = e.body;
  const Quaternion turn = Quaternion::about({0.0, 1.0, 0.0}, 0.3);
  body.state.orientation = turn * body.state.orientation;
  place_rigidly(body, e.particles);
  for (auto j : body.members)
    expect_near(e.particles.position[j] - body.state.centre, rotate(start[j] - body.state.centre, turn), 1e-12);
}

}  // namespace
}  // namespace isph
