#pragma once
#include "isph/bodies/rotation.hpp"
#include "isph/core/vec.hpp"

namespace isph {

// The rigid state of one body: centre of the solid particles, its velocity U, orientation (theta in 2D, a
// unit quaternion in 3D) and spin omega (rotation.hpp).
template <int D>
struct BodyState {
  Vec<D> centre;
  Vec<D> velocity;
  Orientation<D> orientation{};
  Spin<D> omega{};
};

// The force and torque the fluid exerts on a body over one step: viscous and pressure (the modified pressure
// of Eq. 4), in rho_f U^2 L and rho_f U^2 L^2 per unit depth in 2D, rho_f U^2 L^2 and rho_f U^2 L^3 in 3D.
template <int D>
struct FluidLoad {
  Vec<D> force;
  Spin<D> torque{};
};

template <int D>
FluidLoad<D> operator+(FluidLoad<D> a, FluidLoad<D> b) {
  return {a.force + b.force, a.torque + b.torque};
}
template <int D>
FluidLoad<D>& operator+=(FluidLoad<D>& a, const FluidLoad<D>& b) {
  a.force += b.force;
  a.torque += b.torque;
  return a;
}
template <int D>
FluidLoad<D> operator-(FluidLoad<D> a, FluidLoad<D> b) {
  return {a.force - b.force, a.torque - b.torque};
}

}  // namespace isph
