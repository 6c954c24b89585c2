#pragma once
// The particle set: structure of arrays. Each persistent field is registered once, in for_each_field, with
// its name and whether snapshots write it; the VTK writer and the reorder permutation loop over that list.
// Vectors have D components, D = 2 or 3.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "isph/core/vec.hpp"

namespace isph {

inline constexpr std::int32_t fluid_phase = -1;  // phase of a fluid particle; a solid one holds its body index

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> position;
  std::vector<Vec<D>> velocity;
  std::vector<double> pressure;
  std::vector<double> number_density;  // psi_i = sum_j W_ij
  std::vector<double> colour;          // c_i, Eq. (6)
  std::vector<double> density;         // blended rho_i
  std::vector<double> viscosity;       // blended mu_i
  std::vector<std::int32_t> phase;     // fluid_phase or the index of the body
  std::vector<std::int32_t> id;        // index at creation, stable under reordering
  std::vector<Vec<D>> body_offset;     // a solid particle's offset from its body centre at theta = 0
  std::vector<Vec<D>> div_tau;          // the viscous term of the last predictor (at u*, implicit): the next
                                       // implicit solve's starting guess, so kept in checkpoints

  std::size_t size() const { return position.size(); }
  bool is_solid(std::size_t i) const { return phase[i] != fluid_phase; }

  void resize(std::size_t n) {
    for_each_field([n](std::string_view, auto& field, bool) { field.resize(n); });
  }
  // The memory of particles no longer held given back (resize keeps it): a rank's share of a layout that
  // every rank made whole.
  void shrink_to_fit() {
    for_each_field([](std::string_view, auto& field, bool) { field.shrink_to_fit(); });
  }

  // The registry: f(name, field, written_to_snapshots) for every persistent field.
  template <class F>
  void for_each_field(F&& f) {
    f("position", position, true);
    f("velocity", velocity, true);
    f("pressure", pressure, true);
    f("number_density", number_density, true);
    f("colour", colour, true);
    f("density", density, true);
    f("viscosity", viscosity, true);
    f("phase", phase, true);
    f("id", id, true);
    f("body_offset", body_offset, false);
    f("div_tau", div_tau, false);
  }
  template <class F>
  void for_each_field(F&& f) const {
    const_cast<ParticleSet*>(this)->for_each_field(
        [&](std::string_view name, const auto& field, bool out) { f(name, field, out); });
  }
};

}  // namespace isph
