#include "isph/particles/body_layers.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "isph/particles/point_hash.hpp"
#include "isph/shapes/level_sets.hpp"

namespace isph {

namespace {

constexpr double keep_spacing = 0.75;    // in dx: a point this close to a kept one is dropped
constexpr double grid_cell = 0.125;      // in dx: the cells the level sets are traced on
constexpr double core_cap = 1.5;         // in dx: core gaps are measured up to this
constexpr double core_clearance = 0.75;  // in dx: how near the outline the packing may bring a solid point
constexpr double core_start = 0.3;       // in dx: how near the outline a core point may start
constexpr double core_cell = 0.25;       // in dx: the grid whose nodes the core points are taken from
constexpr double pair_spacing = 0.7;     // in dx: the least spacing of a layout (body_fitted.cpp), which a
                                         // mirror pair keeps so that neither of it is dropped there

// The points of phi = level, every closed curve of it sampled at spacing dx, less those of a thin part: a
// point with another point of the level within keep_spacing that is not its neighbour along the curve.
std::vector<Vec2> level_points(const DistanceField& field, double level, double dx) {
  struct Sample {
    Vec2 at;
    std::size_t curve, index, size;
  };
  std::vector<Sample> samples;
  const auto curves = field.contours(level);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto points = sample_contour(field.shape(), level, curves[c], dx);
    if (points.size() < 3) continue;
    for (std::size_t k = 0; k < points.size(); ++k) samples.push_back({points[k], c, k, points.size()});
  }
  const double r = field.shape().bounding_radius() + std::abs(level) + dx;
  PointHash<2> hash({-r, -r}, {r, r}, Domain<2>{}, keep_spacing * dx);
  for (const auto& s : samples) hash.add(s.at);
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& a = samples[i];
    bool thin = false;
    hash.for_each_within(a.at, keep_spacing * dx, [&](std::size_t j, Vec2) {
      const Sample& b = samples[j];
      const std::size_t apart = a.index > b.index ? a.index - b.index : b.index - a.index;
      thin = thin || (j != i && (b.curve != a.curve || (apart != 1 && apart != a.size - 1)));
    });
    if (!thin) out.push_back(a.at);
  }
  return out;
}

// The grid nodes a core point may take: deeper than core_start and keep_spacing from every held point
// (which the packing cannot move apart).
std::vector<Vec2> core_nodes(const Shape& shape, double dx, const std::vector<Vec2>& held) {
  const double r = shape.bounding_radius() + dx;
  PointHash<2> held_hash({-r, -r}, {r, r}, Domain<2>{}, keep_spacing * dx);
  for (const Vec2 p : held) held_hash.add(p);
  std::vector<Vec2> nodes;
  for (const Vec2 n : DistanceField(shape, core_cell * dx, dx).nodes_below(-core_start * dx))
    if (held_hash.clear(n, keep_spacing * dx)) nodes.push_back(n);
  return nodes;
}

// Core points to the body's area (area / dx^2 less the points so far), each at the node furthest from every
// point placed (by a lazy max-heap of the gaps). `mirrored` (a shape symmetric about its axis x = 0): a node
// off the axis is placed with its mirror image or not at all, and none nearer than pair_spacing to a point
// placed. Returns how many points it could not place.
long fill_core(const Shape& shape, double dx, const std::vector<Vec2>& nodes, bool mirrored,
               PointHash<2>& kept, std::vector<DeepPoint>& deep) {
  long count = std::lround(shape.area() / (dx * dx) - static_cast<double>(kept.size()));
  if (count <= 0) return 0;
  const double r = shape.bounding_radius() + dx, cap = core_cap * dx, cell = core_cell * dx;
  // The node at each grid position, for a node's mirror image (nodes lie at whole multiples of the cell).
  auto grid_key = [cell](Vec2 p) { return std::pair{std::lround(p.x / cell), std::lround(p.y / cell)}; };
  std::map<std::pair<long, long>, std::size_t> node_at;
  if (mirrored)
    for (std::size_t j = 0; j < nodes.size(); ++j) node_at[grid_key(nodes[j])] = j;
  PointHash<2> near({-r, -r}, {r, r}, Domain<2>{}, cap);
  for (const Vec2 n : nodes) near.add(n);
  std::vector<double> gap(nodes.size(), cap);
  for (std::size_t k = 0; k < kept.size(); ++k)
    near.for_each_within(kept[k], cap, [&](std::size_t j, Vec2 d) { gap[j] = std::min(gap[j], norm(d)); });
  std::priority_queue<std::pair<double, std::size_t>> heap;
  for (std::size_t j = 0; j < nodes.size(); ++j) heap.push({gap[j], j});
  auto place = [&](std::size_t k) {
    const Vec2 p = nodes[k];
    deep.push_back({p, std::min(core_clearance * dx, -shape.signed_distance(p))});
    kept.add(p);
    --count;
    near.for_each_within(p, cap, [&](std::size_t j, Vec2 d) {
      if (norm(d) < gap[j]) heap.push({gap[j] = norm(d), j});
    });
  };
  const double closest = (mirrored ? pair_spacing : 0.5) * dx;  // below 0.5 dx the packing may not part them
  while (count > 0 && !heap.empty()) {
    const auto [g, k] = heap.top();
    heap.pop();
    if (g != gap[k]) continue;  // stale
    if (g < closest) break;
    if (!mirrored || nodes[k].x == 0.0) {
      place(k);
      continue;
    }
    const auto twin = node_at.find(grid_key({-nodes[k].x, nodes[k].y}));
    if (twin == node_at.end() || 2.0 * std::abs(nodes[k].x) < keep_spacing * dx || count < 2) continue;
    place(k);
    place(twin->second);
  }
  return count;
}

}  // namespace

BodyLayers body_layers(const Shape& shape, double dx, int outer_count) {
  const DistanceField field(shape, grid_cell * dx, (outer_count + 1) * dx);
  const double r = shape.bounding_radius() + (outer_count + 1) * dx;
  BodyLayers layers;
  PointHash<2> kept({-r, -r}, {r, r}, Domain<2>{}, core_cap * dx);
  const double depth = field.deepest();
  for (int m = 1; depth >= (m - 1e-9) * dx; ++m)
    for (const Vec2 p : level_points(field, -(m - 0.5) * dx, dx)) {
      // A deeper level set only where the shape is dx/2 deeper still behind it.
      const bool thick = m == 1 || shape.signed_distance(p - 0.5 * dx * shape.normal(p)) <= -(m - 0.05) * dx;
      if (!thick || !kept.clear(p, keep_spacing * dx)) continue;
      kept.add(p);
      if (m == 1)
        layers.held.push_back(p);
      else
        layers.deep.push_back({p, core_clearance * dx});
    }
  // A mirror-symmetric core where the shape is symmetric and such a core reaches the area; else (an odd point
  // that no node on the axis can take, a body a few dx thin) the area first, without regard to the axis.
  const std::vector<Vec2> nodes = core_nodes(shape, dx, layers.held);
  bool filled = false;
  if (field.mirror_symmetric()) {
    PointHash<2> kept_mirrored = kept;
    std::vector<DeepPoint> deep_mirrored = layers.deep;
    filled = fill_core(shape, dx, nodes, true, kept_mirrored, deep_mirrored) == 0;
    if (filled) layers.deep = std::move(deep_mirrored);
  }
  if (!filled) fill_core(shape, dx, nodes, false, kept, layers.deep);
  for (int m = 1; m <= outer_count; ++m) layers.outer.push_back(level_points(field, (m - 0.5) * dx, dx));
  return layers;
}

}  // namespace isph
