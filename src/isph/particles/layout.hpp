#pragma once
// Initial particle layouts (notes §2): concentric rings about the first body's centre, a square lattice, or
// layers fitted to every body in a lattice (body_fitted.hpp).
#include <cstdint>
#include <functional>

#include "isph/model/model.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

// The particles of a layout that one rank of a distributed run makes: those whose id (the index in the
// whole layout's order) is part, part + parts, part + 2 parts, ... Every rank walks the same points in the
// same order and keeps its own, so that no rank holds the whole layout; the default is all of it.
struct LayoutShare {
  int part = 0;
  int parts = 1;
  bool keeps(std::int64_t id) const { return id % parts == part; }
};

// Fill `particles` with positions and phases (the body whose disk holds a particle owns it); fields other
// than position, phase and id are zeroed. Rings: radii (k - ring_offset) dr, round(2 pi r / dx) particles
// each from angle 0; both layouts keep at least dx/2 from every wall.
// `progress`, where given, hears the share of the work done (0 to 1) now and then. The rings and the lattice
// are walked point by point; a body-fitted layout's positions are made whole (its packing moves them) before
// the share is taken.
ParticleSet<2> make_layout(const Model<2>& c, const std::function<void(double)>& progress = {},
                           LayoutShare share = {});
// In 3D a cubic lattice, the bodies carved from it: a point inside a body's solid is its particle
// ("lattice"); with "body_fitted" a sphere gets concentric shells instead (sphere_shells.hpp) and the other
// solids are packed into the lattice (body_fitted_solids.hpp); "rings", which circle a disk, is an InputError naming the key.
ParticleSet<3> make_layout(const Model<3>& c, const std::function<void(double)>& progress = {},
                           LayoutShare share = {});

// About how many particles make_layout makes (within a few per cent), without making them: one per dx^2
// of the box (the rings: one per dx dr), in floating point, so that any box can be sized.
double layout_size_estimate(const Model<2>& c);
double layout_size_estimate(const Model<3>& c);  // one per dx^3

// Lattice points (i + 1/2) s along an axis of this length: s = dx between walls (the last gap takes what is
// left); along a periodic axis a whole number of spacings nearest dx fills the period, so that the seam is
// one spacing like every other.
struct LatticeAxis {
  int count;
  double spacing;
};
LatticeAxis lattice_axis(double length, double dx, bool periodic);

}  // namespace isph
