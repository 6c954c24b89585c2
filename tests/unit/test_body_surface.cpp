// A no-slip surface for a held body (boundaries/body_surface.hpp, Eq. S1), on a flat outline y = y0 across a
// channel periodic in x: the body's particles below it, the fluid above.
//
// Theory. Let the fluid move as a shear along the outline, u = U_w + g (y - y0) e_x, over a body moving at
// U_w. For each solid particle j, the Shepard means of Eq. (S1) over its fluid neighbours are w_j = g s_j
// and s_j = sum W (y_f - y0) / sum W, so u'_j = U_w - (d_j / s_j) g s_j = U_w + g (y_j - y0): the same line,
// to rounding, at every solid particle that has a fluid neighbour (the lattice's first fluid layer lies dx/2
// above the outline, so the floor s_min = dx/2 never acts). The corrected operators are exact for a linear
// field on a full support (tests/unit/test_viscous.cpp), so the viscous term of every fluid row is zero: the
// fluid feels a no-slip wall with its own viscosity and nothing of the solid's. (The nested form reads two
// supports, deeper than the extrapolation reaches: its rows that meet the body take the pairwise form, as its
// wall band does, operators/viscous.hpp.) With the solid's own rigid
// velocity instead (no extrapolation) the fluid rows at the outline see a kink, g dx / 2 against the line,
// and a term of order mu g / dx.
//
// The load. The body's viscous load sums V_j (div tau)_j over its particles (BodySystem, Eq. 9's weights
// m_j / rho_j = V_j with Re = 1): by the divergence theorem the flux of tau through the outline, mu g per
// unit length, where tau falls from mu g (the extrapolated line) to 0 (the deep particles, which keep the
// body's velocity). The sum is that only as far as the discrete operators are conservative, which they are
// not exactly on a cut support: 1 % is asked.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "isph/boundaries/body_surface.hpp"
#include "isph/operators/viscous.hpp"
#include "support.hpp"

namespace isph {
namespace {

constexpr double kRes = 12.0, kDx = 1.0 / kRes, kWidth = 2.0, kHeight = 2.0, kY0 = 1.0;
constexpr double kShear = 3.0, kMu = 1.0;

// The outline y = y0 of a body moving at U_w along it.
struct FlatSurface {
  double wall_speed;
  double distance(Vec2 x) const { return x.y - kY0; }
  Vec2 velocity(Vec2) const { return {wall_speed, 0.0}; }
};

struct Channel {
  Channel()
      : positions(test::layout_positions(test::box_case(kWidth, kHeight, kRes, Layout::lattice))),
        cloud(positions, domain(), kDx, KernelKind::quintic, 0.6) {
    phase.resize(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) phase[i] = positions[i].y < kY0 ? 0 : fluid_phase;
  }
  static Domain<2> domain() {
    Domain<2> d{kWidth, kHeight};
    d.sides[left_side].kind = d.sides[right_side].kind = SideKind::periodic;
    return d;
  }
  // The shear over a body at U_w: the fluid on the line, the body's particles at U_w.
  std::vector<Vec2> shear(double wall_speed) const {
    std::vector<Vec2> u(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
      u[i] = {phase[i] == fluid_phase ? wall_speed + kShear * (positions[i].y - kY0) : wall_speed, 0.0};
    return u;
  }
  // u with the body's particles extrapolated, Eq. (S1).
  std::vector<Vec2> extrapolated(const std::vector<Vec2>& u, double wall_speed) const {
    std::vector<Vec2> out = u;
    for (std::size_t j = 0; j < cloud.size(); ++j)
      if (phase[j] != fluid_phase)
        out[j] = no_slip_velocity(cloud.nb(), u, phase, FlatSurface{wall_speed}, 0.5 * kDx, j);
    return out;
  }
  // Within a support of the outline and clear of the top and bottom walls' images.
  bool near_outline(std::size_t i) const {
    const double y = positions[i].y;
    return std::abs(y - kY0) < cloud.support() && y > cloud.support() && y < kHeight - cloud.support();
  }
  std::vector<Vec2> viscous_term(ViscousOperator form, const std::vector<Vec2>& u) const {
    ViscousTerm term{form, Blending::harmonic, 0.01 * kDx * kDx};
    std::vector<std::uint8_t> at_body(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) at_body[i] = phase[i] != fluid_phase;
    term.find_wall_band(cloud.nb(), at_body);
    ViscousWorkspace<2> w;
    std::vector<Vec2> out(cloud.size());
    term.apply(cloud.nb(), cloud.correction, u, std::vector<double>(cloud.size(), kMu), w, out);
    return out;
  }

  std::vector<Vec2> positions;
  test::Cloud cloud;
  std::vector<std::int32_t> phase;
};

TEST(NoSlipSurface, ContinuesALinearShearThroughAFlatOutline) {
  const Channel c;
  for (double wall_speed : {0.0, 0.7}) {
    const auto u = c.extrapolated(c.shear(wall_speed), wall_speed);
    double worst = 0.0;
    int seen = 0;
    for (std::size_t j = 0; j < c.cloud.size(); ++j) {
      if (c.phase[j] == fluid_phase || kY0 - c.positions[j].y >= c.cloud.support()) continue;
      const double line = wall_speed + kShear * (c.positions[j].y - kY0);
      worst = std::max(worst, std::abs(u[j].x - line) + std::abs(u[j].y));
      ++seen;
    }
    ASSERT_EQ(seen, 3 * 24);  // the three layers within a support (3 dx) of the outline
    std::cout << "U_w " << wall_speed << ": largest departure of u' from the line " << worst << "\n";
    EXPECT_LT(worst, 1e-12);
    // Deeper than the support no fluid is seen: the body's own velocity.
    for (std::size_t j = 0; j < c.cloud.size(); ++j) {
      if (c.positions[j].y < kY0 - c.cloud.support() - kDx && c.positions[j].y > c.cloud.support()) {
        EXPECT_EQ(u[j].x, wall_speed);
      }
    }
  }
}

TEST(NoSlipSurface, TheFluidRowsSeeOneLineAcrossTheOutlineInBothForms) {
  const Channel c;
  const double wall_speed = 0.7;
  const auto u = c.shear(wall_speed);
  const auto u_ghost = c.extrapolated(u, wall_speed);
  const double scale = kMu * kShear / kDx;
  for (ViscousOperator form : {ViscousOperator::nested, ViscousOperator::pairwise}) {
    const auto with_ghosts = c.viscous_term(form, u_ghost);
    const auto rigid = c.viscous_term(form, u);
    double worst = 0.0, kink = 0.0;
    for (std::size_t i = 0; i < c.cloud.size(); ++i) {
      if (c.phase[i] != fluid_phase || !c.near_outline(i)) continue;
      worst = std::max(worst, norm(with_ghosts[i]) / scale);
      kink = std::max(kink, norm(rigid[i]) / scale);
    }
    std::cout << (form == ViscousOperator::nested ? "nested" : "pairwise")
              << ": largest |div tau| / (mu g / dx) in the fluid rows at the outline, extrapolated " << worst
              << ", the body's own velocity " << kink << "\n";
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(kink, 0.05);  // what the extrapolation removes
  }
}

TEST(NoSlipSurface, TheBodysViscousLoadIsTheWallShearStress) {
  const Channel c;
  const auto u = c.extrapolated(c.shear(0.0), 0.0);
  for (ViscousOperator form : {ViscousOperator::nested, ViscousOperator::pairwise}) {
    const auto V = c.viscous_term(form, u);
    double force = 0.0, across = 0.0;
    for (std::size_t j = 0; j < c.cloud.size(); ++j) {
      if (c.phase[j] == fluid_phase) continue;
      force += c.cloud.volumes[j] * V[j].x;
      across += c.cloud.volumes[j] * V[j].y;
    }
    const double exact = kMu * kShear * kWidth;  // the fluid drags the body along +x
    std::cout << (form == ViscousOperator::nested ? "nested" : "pairwise") << ": body's load " << force
              << " against mu g L = " << exact << " (normal " << across << ")\n";
    EXPECT_NEAR(force, exact, 0.01 * exact);
    EXPECT_NEAR(across, 0.0, 1e-9 * exact);
  }
}

}  // namespace
}  // namespace isph
