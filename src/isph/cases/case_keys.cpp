// The table of case-file keys (case_keys.hpp) and the text of `isph --help` made from it.
#include "isph/cases/case_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <type_traits>

#include "isph/cases/case_file.hpp"
#include "isph/cases/toml_values.hpp"

namespace isph {

std::string Range::text() const {
  if (hi == std::numeric_limits<double>::infinity()) return fmt::format("{} {}", lo_closed ? ">=" : ">", lo);
  return fmt::format("in {}{}, {}{}", lo_closed ? '[' : '(', lo, hi, hi_closed ? ']' : ')');
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr Range positive{0.0, kInfinity, false, false};
constexpr Range non_negative{0.0, kInfinity, true, false};
constexpr Range fraction{0.0, 1.0, true, false};  // [0, 1)
constexpr Range at_least(double lo) { return {lo, kInfinity, true, false}; }

// Whether S is one of the model's D-dimensional parts of that template.
template <class S, template <int> class Of>
constexpr bool is_part_of = std::is_same_v<S, Of<2>> || std::is_same_v<S, Of<3>>;

// The part of a model that a struct S is: one of its sections, or body number `body`. [physical] comes into
// being when one of its keys is read.
template <class S, class C>
auto& part(C& c, std::size_t body) {
  if constexpr (is_part_of<S, Domain> || is_part_of<S, BoxExtent>) return c.domain;
  if constexpr (std::is_same_v<S, Fluid>) return c.fluid;
  if constexpr (is_part_of<S, InitialFlow>) return c.initial;
  if constexpr (is_part_of<S, Forcing>) return c.forcing;
  if constexpr (is_part_of<S, BodySpec>) return c.bodies[body];
  if constexpr (std::is_same_v<S, Contact>) return c.contact;
  if constexpr (std::is_same_v<S, Numerics>) return c.numerics;
  if constexpr (std::is_same_v<S, Output>) return c.output;
  if constexpr (std::is_same_v<S, PhysicalScales>) {
    if constexpr (std::is_const_v<C>) {
      static const PhysicalScales defaults;
      return c.physical ? *c.physical : defaults;
    } else {
      if (!c.physical) c.physical.emplace();
      return *c.physical;
    }
  }
}

template <class S>
constexpr std::string_view section_name() {
  if constexpr (is_part_of<S, Domain> || is_part_of<S, BoxExtent>) return "domain";
  if constexpr (std::is_same_v<S, Fluid>) return "fluid";
  if constexpr (is_part_of<S, InitialFlow>) return "initial";
  if constexpr (is_part_of<S, Forcing>) return "forcing";
  if constexpr (is_part_of<S, BodySpec>) return "bodies";
  if constexpr (std::is_same_v<S, Contact>) return "contact";
  if constexpr (std::is_same_v<S, Numerics>) return "numerics";
  if constexpr (std::is_same_v<S, Output>) return "output";
  if constexpr (std::is_same_v<S, PhysicalScales>) return "physical";
}

void scale_by(double& v, double factor) { v *= factor; }
void scale_by(std::optional<double>& v, double factor) {
  if (v) *v *= factor;
}
template <int D>
void scale_by(Vec<D>& v, double factor) {
  v *= factor;
}
void scale_by(std::vector<Vec2>& points, double factor) {
  for (Vec2& p : points) p *= factor;
}

template <int D>
KeySpec<D> spec_of(std::string_view section, std::string_view name, std::string type, std::string_view units,
                std::string_view meaning, std::optional<Range> range) {
  KeySpec<D> spec;
  spec.section = section;
  spec.name = name;
  spec.type = std::move(type);
  spec.units = units;
  spec.meaning = meaning;
  spec.range = range;
  return spec;
}

template <int D, class S, class T>
KeySpec<D> key(std::string_view name, T S::*field, std::string_view units, std::optional<Range> range,
               std::string_view meaning, Dimension dimension = Dimension::none) {
  KeySpec<D> spec = spec_of<D>(section_name<S>(), name, type_of<T>(), units, meaning, range);
  spec.read = [field](Model<D>& c, std::size_t body, const toml::node& node, const std::string& dotted) {
    read_into(part<S>(c, body).*field, node, dotted);
  };
  spec.show = [field](const Model<D>& c, std::size_t body) { return show(part<S>(c, body).*field); };
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>)
    spec.number = [field](const Model<D>& c, std::size_t body) { return double(part<S>(c, body).*field); };
  spec.dimension = dimension;
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>> ||
                std::is_same_v<T, Vec<D>> || std::is_same_v<T, std::vector<Vec2>>)
    if (dimension != Dimension::none)
      spec.rescale = [field](Model<D>& c, std::size_t body, double factor) {
        scale_by(part<S>(c, body).*field, factor);
      };
  return spec;
}

template <int D, class S, class F, class E, std::size_t N>
KeySpec<D> choice(std::string_view name, F S::*field, const std::array<Named<E>, N>& table,
                  std::string_view meaning) {
  KeySpec<D> spec = spec_of<D>(section_name<S>(), name, "one of " + names_of(table), "", meaning, std::nullopt);
  spec.read = [field, &table](Model<D>& c, std::size_t body, const toml::node& node, const std::string& dotted) {
    part<S>(c, body).*field = F(parse_variant(table, read_string(node, dotted), dotted));
  };
  spec.show = [field, &table](const Model<D>& c, std::size_t body) {
    return fmt::format("\"{}\"", name_of(table, E(part<S>(c, body).*field)));
  };
  for (const Named<E>& entry : table) spec.variants.emplace_back(entry.name, entry.meaning);
  return spec;
}

template <int D>
KeySpec<D> both_blendings() {
  KeySpec<D> spec = choice<D>("blending", &Numerics::viscosity_blending, blending_names,
                        "sets viscosity_blending and density_blending at once");
  spec.read = [](Model<D>& c, std::size_t, const toml::node& node, const std::string& dotted) {
    const Blending scheme = parse_variant(blending_names, read_string(node, dotted), dotted);
    c.numerics.viscosity_blending = c.numerics.density_blending = scheme;
  };
  spec.covers = {"viscosity_blending", "density_blending"};
  return spec;
}

// Whether a wall velocity has a component other than 0.
template <int D>
bool moves(Vec<D> v) {
  for (int k = 0; k < D; ++k)
    if (v[k] != 0.0) return true;
  return false;
}

// A side of the box: "wall", "slip", "periodic", or a table { type = "wall", velocity = [u, v] }.
template <int D>
KeySpec<D> side(SideIndex s) {
  KeySpec<D> spec =
      spec_of<D>("boundaries", side_names[s], "one of " + names_of(side_kind_names), "", "", std::nullopt);
  constexpr std::array<std::string_view, 6> where{"x = 0", "x = width", "y = 0", "y = height", "z = 0", "z = depth"};
  constexpr std::string_view velocity = D == 2 ? "[u, v]" : "[u, v, w]";
  spec.meaning =
      fmt::format("the side {}; a moving wall: {{ type = \"wall\", velocity = {} }} (U)", where[s], velocity);
  spec.read = [s, velocity](Model<D>& c, std::size_t, const toml::node& node, const std::string& dotted) {
    Side<D>& out = c.domain.sides[s];
    out = Side<D>{};
    if (node.is_string()) {
      out.kind = parse_variant(side_kind_names, read_string(node, dotted), dotted);
      return;
    }
    const toml::table* t = node.as_table();
    if (t == nullptr) wrong_type(node, dotted, fmt::format("a string or a table {{ type = ..., velocity = {} }}", velocity));
    for (const auto& [name, value] : *t) {
      const std::string sub = fmt::format("{}.{}", dotted, name.str());
      if (name == "type")
        out.kind = parse_variant(side_kind_names, read_string(value, sub), sub);
      else if (name == "velocity")
        read_into(out.velocity, value, sub);
      else
        throw InputError(fmt::format("unknown key \"{}\" (a side has type and velocity)", sub));
    }
    if (out.kind != SideKind::wall && moves(out.velocity))
      throw InputError(fmt::format("{}.velocity: only a \"wall\" side can move", dotted));
  };
  spec.show = [s](const Model<D>& c, std::size_t) {
    const Side<D>& side = c.domain.sides[s];
    const std::string kind = fmt::format("\"{}\"", name_of(side_kind_names, side.kind));
    if (!moves(side.velocity)) return kind;
    return fmt::format("{{ type = {}, velocity = {} }}", kind, show(side.velocity));
  };
  for (const auto& entry : side_kind_names) spec.variants.emplace_back(entry.name, entry.meaning);
  spec.dimension = Dimension::velocity;
  spec.rescale = [s](Model<D>& c, std::size_t, double factor) { c.domain.sides[s].velocity *= factor; };
  return spec;
}

// domain.dimension: read first, to choose the model (case_file.cpp); in the model it is D itself.
template <int D>
KeySpec<D> dimension_key() {
  KeySpec<D> spec = spec_of<D>("domain", "dimension", type_of<int>(), "", "2 or 3: a plane or a box in space",
                               Range{2.0, 3.0, true, true});
  spec.read = [](Model<D>&, std::size_t, const toml::node&, const std::string&) {};  // checked before
  spec.show = [](const Model<D>&, std::size_t) { return show(D); };
  spec.number = [](const Model<D>&, std::size_t) { return double(D); };
  return spec;
}

// The keys of the box: its extent along each of the D axes and its 2D sides.
template <int D>
std::vector<KeySpec<D>> box_keys() {
  using E = BoxExtent<D>;
  std::vector<KeySpec<D>> box{
      dimension_key<D>(),
      key<D>("width", &E::width, "L", positive,
             D == 2 ? "width of the box [0, width] x [0, height]" : "width of the box [0, width] x [0, height] x [0, depth]",
             Dimension::length),
      key<D>("height", &E::height, "L", positive, "height of the box", Dimension::length)};
  if constexpr (D == 3)
    box.push_back(key<D>("depth", &E::depth, "L", positive, "depth of the box, along z (required in 3D)",
                         Dimension::length));
  for (int s = 0; s < 2 * D; ++s) box.push_back(side<D>(static_cast<SideIndex>(s)));
  return box;
}

// The keys of a body: the same names in 2D and 3D where they mean the same; the shapes, the orientation
// and the spin's components differ with D.
std::vector<KeySpec<2>> body_shape_keys() {
  constexpr int D = 2;
  using B = BodySpec<2>;
  return {
      choice<D>("shape", &B::shape, shape_names, "shape of the body; each shape takes only its own keys"),
      key<D>("diameter", &B::diameter, "L", positive, "disk: diameter", Dimension::length),
      key<D>("semi_axes", &B::semi_axes, "L", std::nullopt, "ellipse: semi-axes [a, b], a along the body's x",
          Dimension::length),
      key<D>("size", &B::size, "L", std::nullopt, "rectangle: [width, height] along the body's axes",
          Dimension::length),
      key<D>("corner_radius", &B::corner_radius, "L", non_negative, "rectangle: radius of its rounded corners",
          Dimension::length),
      key<D>("vertices", &B::vertices, "L", std::nullopt,
          "polygon: vertices counter-clockwise in the body frame; the centroid becomes the centre",
          Dimension::length),
      key<D>("center", &B::center, "L", std::nullopt,
          "initial centre (the shape's centroid); the body keeps at least dx from the walls and other bodies",
          Dimension::length),
      key<D>("angle", &B::angle, "rad", std::nullopt, "initial angle of the body's x axis, counter-clockwise"),
  };
}

std::vector<KeySpec<3>> body_shape_keys_3d() {
  constexpr int D = 3;
  using B = BodySpec<3>;
  return {
      choice<D>("shape", &B::shape, solid_names, "shape of the body; each shape takes only its own keys"),
      key<D>("diameter", &B::diameter, "L", positive, "sphere, cylinder: diameter", Dimension::length),
      key<D>("semi_axes", &B::semi_axes, "L", std::nullopt, "ellipsoid: semi-axes [a, b, c] along the body's x, y, z",
          Dimension::length),
      key<D>("size", &B::size, "L", std::nullopt, "box: [w, h, l] along the body's x, y, z", Dimension::length),
      key<D>("corner_radius", &B::corner_radius, "L", non_negative, "box: radius of its rounded edges and corners",
          Dimension::length),
      key<D>("length", &B::length, "L", positive, "cylinder: length along the body's z", Dimension::length),
      key<D>("center", &B::center, "L", std::nullopt,
          "initial centre (the shape's centroid); the body keeps at least dx from the walls and other bodies",
          Dimension::length),
      key<D>("orientation", &B::orientation, "", std::nullopt,
          "initial orientation [ax, ay, az, angle]: the body frame turned by angle (rad, right-handed) about the "
          "axis"),
  };
}

template <int D>
std::vector<KeySpec<D>> body_keys() {
  using B = BodySpec<D>;
  std::vector<KeySpec<D>> all;
  if constexpr (D == 2)
    all = body_shape_keys();
  else
    all = body_shape_keys_3d();
  std::vector<KeySpec<D>> motion{
      key<D>("density_ratio", &B::density_ratio, "", positive, "R = rho_s / rho_f"),
      key<D>("viscosity_ratio", &B::viscosity_ratio, "", positive, "M = mu_s / mu_f, the solid's viscosity"),
      choice<D>("surface", &B::surface, surface_names, "how the fluid meets the body"),
      choice<D>("motion", &B::motion, motion_names, "how the body moves"),
      key<D>("velocity", &B::velocity, "U", std::nullopt,
          D == 2 ? "prescribed: velocity of the centre [\"u(t)\", \"v(t)\"], expressions in t (muParser)"
                 : "prescribed: velocity of the centre [\"u(t)\", \"v(t)\", \"w(t)\"], expressions in t"),
      key<D>("angular_velocity", &B::angular_velocity, "U/L", std::nullopt,
          D == 2 ? "prescribed: angular velocity, an expression in t, counter-clockwise"
                 : "prescribed: angular velocity [\"wx(t)\", \"wy(t)\", \"wz(t)\"], expressions in t"),
      key<D>("initial_velocity", &B::initial_velocity, "U", std::nullopt, "free: velocity at t = 0",
          Dimension::velocity),
      key<D>("initial_angular_velocity", &B::initial_angular_velocity, "U/L", std::nullopt,
          "free: angular velocity at t = 0", Dimension::rate),
  };
  all.insert(all.end(), motion.begin(), motion.end());
  return all;
}

template <int D>
std::vector<KeySpec<D>> make_keys() {
  using N = Numerics;
  using C = Contact;
  using O = Output;
  using P = PhysicalScales;
  const std::string_view time = "L/U";
  std::vector<KeySpec<D>> all = box_keys<D>();
  std::vector<KeySpec<D>> fluid{
      key<D>("reynolds", &Fluid::reynolds, "", positive,
          "Re = U L / nu; with gravity U = sqrt(g L): Re = rho_f sqrt(g d^3) / mu_f, Eq. (5). Set by "
          "[physical]"),
      key<D>("length", &P::length, "any", positive, "reference length L (the case's lengths are in this unit)"),
      key<D>("density", &P::density, "any", positive, "fluid density rho_f"),
      key<D>("viscosity", &P::viscosity, "any", positive, "fluid dynamic viscosity mu_f"),
      key<D>("gravity", &P::gravity, "any", non_negative, "|g|: U = sqrt(g L); 0: U is `velocity`"),
      key<D>("velocity", &P::velocity, "any", non_negative, "reference velocity U when gravity = 0"),
      choice<D>("units", &P::units, unit_system_names,
             "the name of the unit system [physical] is written in, for the summary's and the plots' labels"),
      key<D>("gravity", &Forcing<D>::gravity, "g", std::nullopt,
          D == 2 ? "gravity; the buoyancy (1 - 1/rho) g drives the bodies (notes §3); [0, 0]: none"
                 : "gravity; the buoyancy (1 - 1/rho) g drives the bodies (notes §3); [0, 0, 0]: none"),
      key<D>("body_force", &Forcing<D>::body_force, "rho_f U^2 / L", std::nullopt,
          "uniform driving force per unit volume (a mean pressure gradient); accelerates particle i by f / "
          "rho_i",
          Dimension::force_density),
      key<D>("velocity", &InitialFlow<D>::velocity, "U", std::nullopt,
          D == 2 ? "initial fluid velocity [\"u(x, y)\", \"v(x, y)\"], expressions in x and y (muParser: _pi, "
                   "sin, exp, ...); default: at rest"
                 : "initial fluid velocity [\"u(x, y, z)\", \"v(x, y, z)\", \"w(x, y, z)\"], expressions in x, y "
                   "and z (muParser: _pi, sin, exp, ...); default: at rest"),
  };
  std::vector<KeySpec<D>> rest{
      choice<D>("model", &C::model, contact_model_names, "the contact law between bodies and with the walls"),
      key<D>("range", &C::range, "dx", positive, "the gap between outlines below which the contact force acts"),
      key<D>("stiffness", &C::stiffness, "1 / (rho_f U^2 L)", positive,
          "epsilon: the contact force at zero gap is 1/stiffness (per unit depth in 2D, in the case's scales)"),
      key<D>("restitution", &C::restitution, "", Range{0.0, 1.0, false, true},
          "spring_dashpot: dry coefficient of restitution e (1: no damping)"),
      key<D>("lubrication", &C::lubrication, "", std::nullopt,
          "spring_dashpot: add the lubrication force the particles do not resolve below 2 range"),
      key<D>("friction", &C::friction, "", non_negative,
          "spring_dashpot: Coulomb coefficient of the tangential contact force (0: frictionless)"),
      key<D>("max_overlap", &C::max_overlap, "dx", positive,
          "outlines interpenetrating deeper than this stop the run (status 3), whatever the model"),
      key<D>("resolution", &N::resolution, "1/L", at_least(4),
          "particles per reference length, L/dx (d/dx in the paper's cases)"),
      choice<D>("layout", &N::layout, layout_names, "initial particle layout"),
      key<D>("ring_offset", &N::ring_offset, "dx", fraction,
          "ring radii (k - offset) dx; 0: the paper's 10 circles"),
      choice<D>("kernel", &N::kernel, kernel_names, "kernel of the derivatives and of psi"),
      choice<D>("colour_kernel", &N::colour_kernel, kernel_names, "kernel of the colour function, Eq. (6)"),
      key<D>("h_over_dx", &N::h_over_dx, "", Range{0.5, 3.0, false, true}, "smoothing length h / dx"),
      both_blendings<D>(),
      choice<D>("viscosity_blending", &N::viscosity_blending, blending_names, "blending of mu, Eq. (7)/(8)"),
      choice<D>("density_blending", &N::density_blending, blending_names, "blending of rho, Eq. (7)/(8)"),
      choice<D>("viscous_operator", &N::viscous_operator, viscous_operator_names, "form of the viscous term"),
      choice<D>("viscous_wall_band", &N::viscous_wall_band, wall_band_names,
             "form of the nested viscous term in rows that meet a wall image"),
      choice<D>("viscous_preconditioner", &N::viscous_preconditioner, viscous_preconditioner_names,
             "preconditioner of the implicit viscous solve"),
      choice<D>("viscous_step", &N::viscous_step, viscous_step_names, "time integration of the viscous term"),
      choice<D>("projection", &N::projection, projection_names, "the pressure projection: whole or incremental"),
      key<D>("viscous_tolerance", &N::viscous_tolerance, "", Range{0.0, 1.0, false, false},
          "relative residual of the implicit viscous solve"),
      key<D>("viscous_max_iterations", &N::viscous_max_iterations, "", at_least(1),
          "iterations before the implicit viscous solve fails"),
      key<D>("viscous_block_size", &N::viscous_block_size, "", at_least(0),
          "the most particles in the stiff block of the implicit viscous solve"),
      choice<D>("rigid_weights", &N::rigid_weights, rigid_weight_names, "weights of the rigid projection"),
      key<D>("cfl", &N::cfl, "", Range{0.0, 1.0, false, true}, "dt <= cfl h / u_max"),
      key<D>("force_number", &N::force_number, "", positive, "dt <= force_number sqrt(h / |f|max)"),
      key<D>("dt_max", &N::dt_max, time, positive, "largest time step", Dimension::time),
      key<D>("dt_min", &N::dt_min, time, non_negative, "a step below this (and < dt_max) stops the run",
          Dimension::time),
      key<D>("viscous_limit", &N::viscous_limit, "", std::nullopt,
          "dt <= viscous_number rho h^2 Re / mu over the fluid particles, with the explicit viscous step"),
      key<D>("viscous_number", &N::viscous_number, "", positive, "coefficient of the viscous limit"),
      key<D>("shifting", &N::shifting, "", non_negative, "shifting coefficient beta (Xu et al. 2009); 0: off"),
      key<D>("density_relaxation", &N::density_relaxation, "", Range{0.0, 1.0, true, true},
          "alpha of the pressure source's term alpha (1 - psi/psi_0)/(dt h/U) that fills voids; 0: off (the paper)"),
      key<D>("end_time", &N::end_time, time, positive, "simulated time at which the run ends", Dimension::time),
      key<D>("tensor_det_min", &N::tensor_det_min, "", fraction, "where det a is below this, a = I"),
      key<D>("laplacian_eta2", &N::laplacian_eta2, "h^2", Range{0.0, 1.0, true, true},
          "eta^2 of the Laplacian's denominator r^2 + eta^2, Eq. (20) (notes §4)"),
      key<D>("max_velocity", &N::max_velocity, "U", positive, "u_max above this stops the run",
          Dimension::velocity),
      choice<D>("ppe_solver", &N::ppe_solver, linear_solver_names, "linear solver of the pressure equation"),
      key<D>("ppe_tolerance", &N::ppe_tolerance, "", Range{0.0, 1.0, false, false},
          "relative residual of the PPE"),
      key<D>("ppe_max_iterations", &N::ppe_max_iterations, "", at_least(1), "iterations before the solve fails"),
      key<D>("ppe_amg_reuse", &N::ppe_amg_reuse, "steps", at_least(1),
          "steps one BoomerAMG hierarchy may serve before it is rebuilt (bicgstab-amg); 1: every step"),
      choice<D>("ppe_smoother", &N::ppe_smoother, amg_smoother_names,
             "smoother of the BoomerAMG V-cycle (bicgstab-amg)"),
      key<D>("reorder_interval", &N::reorder_interval, "steps", at_least(1),
          "steps between reorderings by cell"),
      key<D>("max_steps", &N::max_steps, "steps", at_least(0),
          "the run stops after this many steps; 0: no limit"),
      key<D>("memory_limit", &N::memory_limit, "GiB", non_negative,
          "a case whose estimated memory exceeds this is refused before its set-up; 0: the memory "
          "available when it starts"),
      key<D>("snapshot_interval", &O::snapshot_interval, time, non_negative,
          "time between VTK snapshots; 0: none", Dimension::time),
      key<D>("crossing_height", &O::crossing_height, "L", std::nullopt,
          "the paper's observable: t and u_y where the first body's centre first crosses this height "
          "(Table 2; the paper's cases set 6), its drift before y = 1, and one more snapshot there (Fig. "
          "3-4); in [0, domain.height]; unset: none",
          Dimension::length),
      key<D>("plots", &O::plots, "", std::nullopt, "draw the plots at the end of the run"),
      key<D>("history_bodies", &O::history_bodies, "", at_least(0),
          "history.csv has columns for the first this many bodies (bodies.csv has them all)"),
      key<D>("bodies_interval", &O::bodies_interval, time, non_negative,
          "time between the rows of bodies.csv; 0: every step", Dimension::time),
      key<D>("progress_interval", &O::progress_interval, "s", non_negative,
          "wall seconds between progress lines"),
      key<D>("checkpoints", &O::checkpoints, "", std::nullopt,
          "write checkpoints to checkpoints/ (isph resume continues from the latest)"),
      key<D>("checkpoint_interval", &O::checkpoint_interval, time, non_negative,
          "simulated time between checkpoints; 0: a quarter of numerics.end_time", Dimension::time),
      key<D>("checkpoint_wall_interval", &O::checkpoint_wall_interval, "s", non_negative,
          "wall seconds between checkpoints besides; 0: none by the clock"),
  };
  all.insert(all.end(), fluid.begin(), fluid.end());
  const std::vector<KeySpec<D>> bodies = body_keys<D>();
  all.insert(all.end(), bodies.begin(), bodies.end());
  all.insert(all.end(), rest.begin(), rest.end());
  return all;
}

}  // namespace

template <int D>
const std::vector<KeySpec<D>>& keys() {
  static const std::vector<KeySpec<D>> table = make_keys<D>();
  return table;
}

template <int D>
const KeySpec<D>* find_key(std::string_view section, std::string_view name) {
  const auto& all = keys<D>();
  const auto it = std::find_if(all.begin(), all.end(),
                               [&](const KeySpec<D>& k) { return k.section == section && k.name == name; });
  return it == all.end() ? nullptr : &*it;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = std::exchange(row[0], i);
    for (std::size_t j = 1; j <= b.size(); ++j)
      diagonal =
          std::exchange(row[j], std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])}));
  }
  return row.back();
}

template <int D>
std::string suggestion(std::string_view section, std::string_view name) {
  const KeySpec<D>* best = nullptr;
  std::size_t best_distance = 3;
  for (const KeySpec<D>& spec : keys<D>())
    if (spec.section == section && edit_distance(spec.name, name) < best_distance) {
      best = &spec;
      best_distance = edit_distance(spec.name, name);
    }
  return best ? fmt::format(" (did you mean \"{}\"?)", best->name) : "";
}

namespace {

// A key of 3D cases that --help lists apart: one 2D cases lack, or one whose choices differ (a body's shape).
bool is_own_3d_key(const KeySpec<3>& spec) {
  const KeySpec<2>* in_2d = find_key<2>(spec.section, spec.name);
  return in_2d == nullptr || in_2d->variants != spec.variants;
}

// One key's entry in --help: its path, default, type, units, range and meaning, and a choice's table.
template <int D>
std::string described(const KeySpec<D>& spec, const Model<D>& defaults) {
  std::string details = spec.type;
  if (!spec.units.empty()) details += fmt::format(" [{}]", spec.units);
  if (spec.range) details += ", " + spec.range->text();
  std::string out = fmt::format("  {} = {}\n      {}: {}\n", key_path(spec, "N"), spec.show(defaults, 0), details,
                                spec.meaning);
  for (const auto& [name, meaning] : spec.variants)
    if (spec.covers.empty()) out += fmt::format("        {:<18} {}\n", fmt::format("\"{}\"", name), meaning);
  return out;
}

}  // namespace

std::string describe_keys() {
  Model<2> defaults;
  defaults.bodies.emplace_back();
  std::string out =
      "Case file keys: lengths in the case's unit L (the disk diameter d in the paper's cases), velocities "
      "in U\n"
      "(sqrt(g L) with gravity), times in L/U; [physical] gives L and U in physical units.\n"
      "Any key can be set from the command line: --set numerics.resolution=12, --set "
      "bodies.0.center=[3,16].\n";
  std::string_view section;
  for (const KeySpec<2>& spec : keys<2>()) {
    if (spec.section != section) {
      section = spec.section;
      out += section == "bodies" ? "\n[[bodies]]  (one table per body; none: a fluid alone)\n"
                                 : fmt::format("\n[{}]\n", section);
    }
    out += described(spec, defaults);
  }
  out +=
      "\nA 3D case (domain.dimension = 3): the box [0, width] x [0, height] x [0, depth]; every vector key "
      "takes\n[x, y, z], initial.velocity three expressions in x, y and z, a body's spin three components. Its "
      "own keys:\n";
  Model<3> defaults_3d;
  defaults_3d.bodies.emplace_back();
  for (const KeySpec<3>& spec : keys<3>())
    if (is_own_3d_key(spec)) out += described(spec, defaults_3d);
  return out;
}

std::vector<std::string> key_names() {
  std::vector<std::string> names;
  for (const KeySpec<2>& spec : keys<2>()) names.push_back(key_path(spec, "N"));
  for (const KeySpec<3>& spec : keys<3>())
    if (find_key<2>(spec.section, spec.name) == nullptr) names.push_back(key_path(spec, "N"));
  return names;
}

template <int D>
std::vector<std::pair<std::string, std::string>> model_listing(const Model<D>& c) {
  std::vector<std::pair<std::string, std::string>> listing;
  for (const KeySpec<D>& spec : keys<D>()) {
    if (spec.section != "bodies") {
      listing.emplace_back(key_path(spec, ""), spec.show(c, 0));
      continue;
    }
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
      listing.emplace_back(key_path(spec, std::to_string(b)), spec.show(c, b));
  }
  return listing;
}

#define ISPH_CASE_KEYS(D)                                                                      \
  template const std::vector<KeySpec<D>>& keys<D>();                                           \
  template const KeySpec<D>* find_key<D>(std::string_view, std::string_view);                  \
  template std::string suggestion<D>(std::string_view, std::string_view);                      \
  template std::vector<std::pair<std::string, std::string>> model_listing(const Model<D>&);
ISPH_CASE_KEYS(2)
ISPH_CASE_KEYS(3)
#undef ISPH_CASE_KEYS

}  // namespace isph
