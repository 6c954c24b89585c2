#pragma once
// The bodies' motion under contact over one fluid step, sub-stepped so that a stiff contact does not shorten
// the fluid's step (docs/decisions.md "Contact"): every other force on a body is held at its value of the
// step, the contact forces are evaluated afresh at every sub-step, and what the fluid step receives is the
// impulse of the contact over the step. Written once for D = 2 and 3: what a placed body is and the gap
// between two (contact/gap.hpp, contact/solid_gap.hpp) and what a rotation is (bodies/rotation.hpp) differ.
#include <cstdint>
#include <limits>
#include <vector>

#include "isph/bodies/rotation.hpp"
#include "isph/contact/body_pairs.hpp"
#include "isph/contact/contact_law.hpp"
#include "isph/contact/gap.hpp"
#include "isph/contact/solid_gap.hpp"
#include "isph/model/boundary.hpp"
#include "isph/shapes/placed_solid.hpp"
#include "isph/shapes/shape.hpp"

namespace isph {

// A body's orientation as placed (Placed<D>, shapes/placed_solid.hpp).
inline double& orientation_of(PlacedShape& p) { return p.angle; }
inline Quaternion& orientation_of(PlacedSolid& p) { return p.orientation; }

// The inertia of a body that contact does not turn (a held one): an infinite polar moment in 2D, the zero
// tensor (whose spin_of is none) in 3D.
template <int D>
inline const Inertia<D> unturned_inertia{};
template <>
inline const double unturned_inertia<2> = std::numeric_limits<double>::infinity();

// One body as the contact sees it: where it is and how it moves at the start of the step, the acceleration
// of every other force, and its mass and moment of inertia (in 3D the world-frame tensor at the start of the
// step, held over it; infinite mass for a held body: contact does not move it).
template <int D>
struct ContactBody {
  Placed<D> placed;
  double radius = 0.0;  // bounding radius
  Vec<D> velocity;
  Spin<D> omega{};
  Vec<D> acceleration;
  Spin<D> angular_acceleration{};
  double mass = std::numeric_limits<double>::infinity();
  Inertia<D> inertia = unturned_inertia<D>;

  bool movable() const { return std::isfinite(mass); }
};

// What contact gave a body over the step: the integral of its force and of its torque about the centre, and
// how far the sub-stepped motion moved and turned the body beyond what the trapezoidal rule of the fluid step
// makes of that impulse (dt/2 of the velocity it adds, Eq. (C5)): the fluid step adds these to its own
// update of the body, so that the body ends where the resolved contact puts it. In 3D the turn is a rotation
// vector (its angle about its direction, in the world frame).
template <int D>
struct ContactImpulse {
  Vec<D> linear;
  Spin<D> angular{};
  Vec<D> displacement;
  Spin<D> turn{};
};

// The closest pair of outlines, for the overlap check: b = wall_partner(side) for a wall.
struct ClosestApproach {
  double gap = std::numeric_limits<double>::infinity();
  std::int32_t a = -1, b = -1;
};
constexpr std::int32_t wall_partner(SideIndex side) { return -1 - static_cast<std::int32_t>(side); }

// The force of one contact on its first body (minus it on the second), and the torques on both.
template <int D>
struct ContactForce {
  Vec<D> force;
  Spin<D> torque_a{}, torque_b{};
  bool acted = false;
};

struct ContactReport {
  int substeps = 0;  // 0: no pair within reach, no contact work this step
  int active = 0;    // pairs and body-wall contacts on which the law acted at some sub-step
};

template <int D>
class ContactDynamics {
 public:
  // `spacing` is the outline sampling of 2D gaps other than disks' (about dx / 8).
  ContactDynamics(const Contact& spec, double dx, double reynolds, const Domain<D>& domain);

  // Sub-steps the bodies over dt: their placements and velocities end at the sub-stepped state, and
  // impulses[b] holds what contact gave body b.
  ContactReport integrate(std::vector<ContactBody<D>>& bodies, double dt, std::vector<ContactImpulse<D>>& impulses);

  // The closest approach among the bodies and to the walls, over pairs within `reach`; none: gap = reach and
  // no partners.
  ClosestApproach closest(const std::vector<ContactBody<D>>& bodies, double reach);

  const ContactLaw<D>& law() const { return law_; }

 private:
  struct WallContact {
    std::int32_t body;
    SideIndex side;
  };
  void find_candidates(const std::vector<ContactBody<D>>& bodies, double reach);
  // The force of one pair on a (-force on b) or of one wall, with their torques about the centres.
  ContactForce<D> pair_force(const std::vector<ContactBody<D>>& bodies, std::int32_t a, std::int32_t b) const;
  ContactForce<D> wall_force(const std::vector<ContactBody<D>>& bodies, const WallContact& w) const;
  void sum_forces(const std::vector<ContactBody<D>>& bodies);  // into forces_, torques_, acted_

  ContactLaw<D> law_;
  Domain<D> domain_;
  double spacing_;
  BodyPairSearch<D> search_;
  std::vector<Vec<D>> centres_;
  std::vector<double> radii_;
  std::vector<BodyPair<D>> pairs_;
  std::vector<WallContact> walls_;
  std::vector<ContactForce<D>> candidate_forces_;  // per candidate: pairs, then walls
  std::vector<Vec<D>> forces_;
  std::vector<Spin<D>> torques_;
  std::vector<char> acted_;  // per candidate (pairs, then walls)
};

}  // namespace isph
