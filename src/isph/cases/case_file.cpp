// Case files. One table of keys (make_keys below) drives the reader, the range checks and describe_keys();
// the --set overrides (case_overrides.hpp) are applied to the TOML tree first, so the same checks apply.
#include "isph/cases/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include "isph/cases/case_overrides.hpp"

namespace isph {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::array<std::string_view, 5> kSections{"domain", "fluid", "bodies", "numerics", "output"};
constexpr std::array<Named<std::string_view>, 1> shape_names{{{"disk", "disk", "circular disk"}}};

// ---- Where a value came from, for messages: "C100.toml:12: ..." or "... (from --set)".

struct Origin {
  std::string file;
  std::uint32_t line = 0;
};
using Origins = std::map<std::string, Origin>;  // dotted key -> where its value was written

Origin origin_of(const toml::source_region& where) {
  return {where.path ? *where.path : std::string(kFromSet), where.begin.line};
}

std::string located(const Origin& origin, std::string_view message) {
  if (origin.file == kFromSet || origin.line == 0) return fmt::format("{} (from --set)", message);
  return fmt::format("{}:{}: {}", origin.file, origin.line, message);
}

std::string located(const Origins& origins, const std::string& key, std::string_view message) {
  const auto it = origins.find(key);
  return it == origins.end() ? std::string(message) : located(it->second, message);
}

// ---- Allowed values of a numeric key.

struct Range {
  double lo = -kInfinity, hi = kInfinity;
  bool lo_closed = false, hi_closed = false;

  bool contains(double v) const { return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi); }
  std::string text() const {
    if (hi == kInfinity) return fmt::format("{} {}", lo_closed ? ">=" : ">", lo);
    return fmt::format("in {}{}, {}{}", lo_closed ? '[' : '(', lo, hi, hi_closed ? ']' : ')');
  }
};
constexpr Range positive{0.0, kInfinity, false, false};
constexpr Range non_negative{0.0, kInfinity, true, false};
constexpr Range fraction{0.0, 1.0, true, false};  // [0, 1)
constexpr Range at_least(double lo) { return {lo, kInfinity, true, false}; }

// ---- Reading one TOML value into one field; errors name the key (the caller adds the line).

std::string_view type_name(const toml::node& node) {  // indexed by toml::node_type
  constexpr std::array<std::string_view, 10> names{
      "nothing",   "a table", "an array", "a string",   "an integer", "a floating-point number",
      "a boolean", "a date",  "a time",   "a date-time"};
  static_assert(static_cast<std::size_t>(toml::node_type::date_time) == names.size() - 1);
  return names[static_cast<std::size_t>(node.type())];
}

[[noreturn]] void wrong_type(const toml::node& node, const std::string& key, std::string_view expected) {
  throw InputError(fmt::format("{} must be {}, not {}", key, expected, type_name(node)));
}

void read_into(double& out, const toml::node& node, const std::string& key) {
  if (!node.is_number()) wrong_type(node, key, "a number");
  out = node.is_integer() ? static_cast<double>(node.as_integer()->get()) : node.as_floating_point()->get();
  if (!std::isfinite(out)) throw InputError(fmt::format("{} must be a finite number", key));
}

void read_into(int& out, const toml::node& node, const std::string& key) {
  if (!node.is_integer()) wrong_type(node, key, "an integer");
  const std::int64_t value = node.as_integer()->get();
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
    throw InputError(fmt::format("{} = {} is too large", key, value));
  out = static_cast<int>(value);
}

void read_into(bool& out, const toml::node& node, const std::string& key) {
  if (!node.is_boolean()) wrong_type(node, key, "true or false");
  out = node.as_boolean()->get();
}

void read_into(Vec2& out, const toml::node& node, const std::string& key) {
  const toml::array* pair = node.as_array();
  if (pair == nullptr) wrong_type(node, key, "an array [x, y]");
  if (pair->size() != 2) throw InputError(fmt::format("{} must be [x, y], not {} values", key, pair->size()));
  read_into(out.x, *pair->get(0), key + "[0]");
  read_into(out.y, *pair->get(1), key + "[1]");
}

std::string read_string(const toml::node& node, const std::string& key) {
  if (!node.is_string()) wrong_type(node, key, "a string");
  return node.as_string()->get();
}

std::string show(double v) { return fmt::format("{}", v); }
std::string show(int v) { return fmt::format("{}", v); }
std::string show(bool v) { return v ? "true" : "false"; }
std::string show(Vec2 v) { return fmt::format("[{}, {}]", v.x, v.y); }

template <class T>
std::string type_of() {
  if constexpr (std::is_same_v<T, double>) return "number";
  if constexpr (std::is_same_v<T, int>) return "integer";
  if constexpr (std::is_same_v<T, bool>) return "boolean";
  if constexpr (std::is_same_v<T, Vec2>) return "[x, y]";
}

// ---- The key table.

// The part of a Case that a config struct S is: one of its sections, or body number `body`.
template <class S, class C>
auto& part(C& c, std::size_t body) {
  if constexpr (std::is_same_v<S, DomainConfig>) return c.domain;
  if constexpr (std::is_same_v<S, FluidConfig>) return c.fluid;
  if constexpr (std::is_same_v<S, BodyConfig>) return c.bodies[body];
  if constexpr (std::is_same_v<S, NumericsConfig>) return c.numerics;
  if constexpr (std::is_same_v<S, OutputConfig>) return c.output;
}

template <class S>
constexpr std::string_view section_name() {
  if constexpr (std::is_same_v<S, DomainConfig>) return "domain";
  if constexpr (std::is_same_v<S, FluidConfig>) return "fluid";
  if constexpr (std::is_same_v<S, BodyConfig>) return "bodies";
  if constexpr (std::is_same_v<S, NumericsConfig>) return "numerics";
  if constexpr (std::is_same_v<S, OutputConfig>) return "output";
}

struct KeySpec {
  std::string_view section;  // one of kSections
  std::string_view name;
  std::string type;        // what the value must be: "number", "one of ...", ...
  std::string_view units;  // empty: dimensionless
  std::string_view meaning;
  std::optional<Range> range;
  std::function<void(Case&, std::size_t body, const toml::node&, const std::string& key)> read;
  std::function<std::string(const Case&, std::size_t body)> show;
  std::function<double(const Case&, std::size_t body)> number;  // set where `range` is
  std::vector<std::string_view> covers;  // keys of the same section that an override of this key replaces
  std::vector<std::pair<std::string_view, std::string_view>> variants;  // name, meaning (a choice's table)
};

KeySpec spec_of(std::string_view section, std::string_view name, std::string type, std::string_view units,
                std::string_view meaning, std::optional<Range> range) {
  KeySpec spec;
  spec.section = section;
  spec.name = name;
  spec.type = std::move(type);
  spec.units = units;
  spec.meaning = meaning;
  spec.range = range;
  return spec;
}

template <class S, class T>
KeySpec key(std::string_view name, T S::*field, std::string_view units, std::optional<Range> range,
            std::string_view meaning) {
  KeySpec spec = spec_of(section_name<S>(), name, type_of<T>(), units, meaning, range);
  spec.read = [field](Case& c, std::size_t body, const toml::node& node, const std::string& dotted) {
    read_into(part<S>(c, body).*field, node, dotted);
  };
  spec.show = [field](const Case& c, std::size_t body) { return show(part<S>(c, body).*field); };
  if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>)
    spec.number = [field](const Case& c, std::size_t body) { return double(part<S>(c, body).*field); };
  return spec;
}

template <class S, class F, class E, std::size_t N>
KeySpec choice(std::string_view name, F S::*field, const std::array<Named<E>, N>& table,
               std::string_view meaning) {
  KeySpec spec = spec_of(section_name<S>(), name, "one of " + names_of(table), "", meaning, std::nullopt);
  spec.read = [field, &table](Case& c, std::size_t body, const toml::node& node, const std::string& dotted) {
    part<S>(c, body).*field = F(parse_variant(table, read_string(node, dotted), dotted));
  };
  spec.show = [field, &table](const Case& c, std::size_t body) {
    return fmt::format("\"{}\"", name_of(table, E(part<S>(c, body).*field)));
  };
  for (const Named<E>& entry : table) spec.variants.emplace_back(entry.name, entry.meaning);
  return spec;
}

KeySpec both_blendings() {
  KeySpec spec = choice("blending", &NumericsConfig::viscosity_blending, blending_names,
                        "sets viscosity_blending and density_blending at once");
  spec.read = [](Case& c, std::size_t, const toml::node& node, const std::string& dotted) {
    const Blending scheme = parse_variant(blending_names, read_string(node, dotted), dotted);
    c.numerics.viscosity_blending = c.numerics.density_blending = scheme;
  };
  spec.covers = {"viscosity_blending", "density_blending"};
  return spec;
}

std::vector<KeySpec> make_keys() {
  using D = DomainConfig;
  using B = BodyConfig;
  using N = NumericsConfig;
  using O = OutputConfig;
  const std::string_view time = "sqrt(d/g)";
  return {
      key("width", &D::width, "d", positive, "width of the box [0, width] x [0, height]"),
      key("height", &D::height, "d", positive, "height of the box; gravity points along -y"),
      key("reynolds", &FluidConfig::reynolds, "", positive, "Re = rho_f sqrt(g d^3) / mu_f, Eq. (5)"),
      choice("shape", &B::shape, shape_names, "shape of the body"),
      key("diameter", &B::diameter, "d", positive, "diameter of the disk"),
      key("center", &B::center, "d", std::nullopt,
          "initial centre; the body keeps at least dx from the walls"),
      key("density_ratio", &B::density_ratio, "", positive, "R = rho_s / rho_f"),
      key("viscosity_ratio", &B::viscosity_ratio, "", positive, "M = mu_s / mu_f, the solid's viscosity"),
      key("resolution", &N::resolution, "1/d", at_least(4), "particles per diameter d/dx; dx = 1/resolution"),
      choice("layout", &N::layout, layout_names, "initial particle layout"),
      key("ring_offset", &N::ring_offset, "dx", fraction,
          "ring radii (k - offset) dx; 0: the paper's 10 circles"),
      choice("kernel", &N::kernel, kernel_names, "kernel of the derivatives and of psi"),
      choice("colour_kernel", &N::colour_kernel, kernel_names, "kernel of the colour function, Eq. (6)"),
      key("h_over_dx", &N::h_over_dx, "", Range{0.5, 3.0, false, true}, "smoothing length h / dx"),
      both_blendings(),
      choice("viscosity_blending", &N::viscosity_blending, blending_names, "blending of mu, Eq. (7)/(8)"),
      choice("density_blending", &N::density_blending, blending_names, "blending of rho, Eq. (7)/(8)"),
      choice("viscous_operator", &N::viscous_operator, viscous_operator_names, "form of the viscous term"),
      choice("viscous_step", &N::viscous_step, viscous_step_names, "time integration of the viscous term"),
      key("viscous_tolerance", &N::viscous_tolerance, "", Range{0.0, 1.0, false, false},
          "relative residual of the implicit viscous solve"),
      key("viscous_max_iterations", &N::viscous_max_iterations, "", at_least(1),
          "iterations before the implicit viscous solve fails"),
      choice("rigid_weights", &N::rigid_weights, rigid_weight_names, "weights of the rigid projection"),
      key("cfl", &N::cfl, "", Range{0.0, 1.0, false, true}, "dt <= cfl h / u_max"),
      key("force_number", &N::force_number, "", positive, "dt <= force_number sqrt(h / |f|max)"),
      key("dt_max", &N::dt_max, time, positive, "largest time step"),
      key("dt_min", &N::dt_min, time, non_negative, "a step below this (and < dt_max) stops the run"),
      key("viscous_limit", &N::viscous_limit, "", std::nullopt,
          "also dt <= viscous_number rho h^2 Re / mu over fluid particles (needed by WAM)"),
      key("viscous_number", &N::viscous_number, "", positive, "coefficient of the viscous limit"),
      key("shifting", &N::shifting, "", non_negative, "shifting coefficient beta (Xu et al. 2009); 0: off"),
      key("end_time", &N::end_time, time, positive, "simulated time at which the run ends"),
      key("tensor_det_min", &N::tensor_det_min, "", fraction, "where det a is below this, a = I"),
      key("max_velocity", &N::max_velocity, "sqrt(g d)", positive, "u_max above this stops the run"),
      choice("ppe_solver", &N::ppe_solver, linear_solver_names, "linear solver of the pressure equation"),
      key("ppe_tolerance", &N::ppe_tolerance, "", Range{0.0, 1.0, false, false},
          "relative residual of the PPE"),
      key("ppe_max_iterations", &N::ppe_max_iterations, "", at_least(1), "iterations before the solve fails"),
      key("ppe_amg_reuse", &N::ppe_amg_reuse, "steps", at_least(1),
          "steps one BoomerAMG hierarchy may serve before it is rebuilt (bicgstab-amg); 1: every step"),
      key("ppe_ranks", &N::ppe_ranks, "", Range{1.0, 64.0, true, true},
          "MPI ranks of the bicgstab-amg solve: this process and ppe_ranks - 1 helper processes"
          " (the Eigen solvers ignore it)"),
      key("reorder_interval", &N::reorder_interval, "steps", at_least(1),
          "steps between reorderings by cell"),
      key("max_steps", &N::max_steps, "steps", at_least(0),
          "the run stops after this many steps; 0: no limit"),
      key("snapshot_interval", &O::snapshot_interval, time, non_negative,
          "time between VTK snapshots; 0: none"),
      key("snapshot_at_y", &O::snapshot_at_y, "d", std::nullopt,
          "write one more snapshot when the first body's centre first reaches this height (Fig. 3-4); < 0: none"),
      key("plots", &O::plots, "", std::nullopt, "draw the plots at the end of the run"),
      key("progress_interval", &O::progress_interval, "s", non_negative,
          "wall seconds between progress lines"),
  };
}

const std::vector<KeySpec>& keys() {
  static const std::vector<KeySpec> table = make_keys();
  return table;
}

const KeySpec* find_key(std::string_view section, std::string_view name) {
  const auto& all = keys();
  const auto it = std::find_if(all.begin(), all.end(),
                               [&](const KeySpec& k) { return k.section == section && k.name == name; });
  return it == all.end() ? nullptr : &*it;
}

std::string key_path(const KeySpec& spec, std::string_view body) {
  if (spec.section == "bodies") return fmt::format("bodies.{}.{}", body, spec.name);
  return fmt::format("{}.{}", spec.section, spec.name);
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

std::string suggestion(std::string_view section, std::string_view name) {
  const KeySpec* best = nullptr;
  std::size_t best_distance = 3;
  for (const KeySpec& spec : keys())
    if (spec.section == section && edit_distance(spec.name, name) < best_distance) {
      best = &spec;
      best_distance = edit_distance(spec.name, name);
    }
  return best ? fmt::format(" (did you mean \"{}\"?)", best->name) : "";
}

// ---- From the TOML tree to a Case.

void read_key(const KeySpec& spec, const toml::node& node, Case& c, std::size_t body, const std::string& key,
              Origins& origins) {
  const Origin origin = origin_of(node.source());
  try {
    spec.read(c, body, node, key);
  } catch (const InputError& e) {
    throw InputError(located(origin, e.what()));
  }
  origins[key] = origin;
}

void read_table(const toml::table& table, std::string_view section, const std::string& prefix, Case& c,
                std::size_t body, Origins& origins) {
  for (const auto& [name, node] : table)
    if (find_key(section, name.str()) == nullptr)
      throw InputError(located(
          origin_of(name.source()),
          fmt::format("unknown key \"{}.{}\"{}", prefix, name.str(), suggestion(section, name.str()))));
  for (const KeySpec& spec : keys()) {
    if (spec.section != section) continue;
    if (const toml::node* node = table.get(spec.name))
      read_key(spec, *node, c, body, fmt::format("{}.{}", prefix, spec.name), origins);
  }
}

void read_bodies(const toml::node& node, Case& c, Origins& origins) {
  const toml::array* list = node.as_array();
  if (list == nullptr || !list->is_array_of_tables())
    throw InputError(located(origin_of(node.source()), "bodies must be a list of tables: write [[bodies]]"));
  c.bodies.resize(list->size());
  for (std::size_t i = 0; i < list->size(); ++i)
    read_table(*list->get(i)->as_table(), "bodies", fmt::format("bodies.{}", i), c, i, origins);
}

Case convert(const toml::table& root, Origins& origins) {
  Case c;
  for (const auto& [name, node] : root) {
    const std::string section(name.str());
    const bool known = std::find(kSections.begin(), kSections.end(), section) != kSections.end();
    if (section == "bodies") {
      read_bodies(node, c, origins);
    } else if (known && node.is_table()) {
      read_table(*node.as_table(), section, section, c, 0, origins);
    } else {
      const std::string what = known ? fmt::format("{} must be a section [{}]", section, section)
                               : node.is_table()
                                   ? fmt::format("unknown section \"[{}]\"", section)
                                   : fmt::format("unknown key \"{}\" outside any section", section);
      throw InputError(located(origin_of(name.source()), what));
    }
  }
  return c;
}

// Applies one --set override and removes the keys it replaces (numerics.blending: both blendings).
void apply_set(toml::table& root, std::string_view assignment) {
  const OverrideTarget target = apply_override(root, assignment);
  if (const KeySpec* spec = find_key(target.section, target.key))
    for (std::string_view covered : spec->covers) target.table->erase(covered);
}

// ---- Validation.

void check_ranges(const Case& c, const Origins& origins) {
  for (const KeySpec& spec : keys()) {
    const std::size_t count = spec.section == "bodies" ? c.bodies.size() : 1;
    for (std::size_t body = 0; spec.range && body < count; ++body) {
      if (spec.range->contains(spec.number(c, body))) continue;
      const std::string key = key_path(spec, std::to_string(body));
      throw InputError(located(origins, key,
                               fmt::format("{} = {} is out of range: it must be {} ({})", key,
                                           spec.show(c, body), spec.range->text(), spec.meaning)));
    }
  }
  if (c.numerics.dt_min >= c.numerics.dt_max)
    throw InputError(located(origins, "numerics.dt_min",
                             fmt::format("numerics.dt_min = {} must be less than numerics.dt_max = {}",
                                         c.numerics.dt_min, c.numerics.dt_max)));
}

constexpr double kSlack = 1e-9;  // relative: a gap of exactly dx, up to rounding, is enough

void check_inside_box(const Case& c, std::size_t i, const Origins& origins) {
  const BodyConfig& body = c.bodies[i];
  const double r = 0.5 * body.diameter;
  const Vec2 x = body.center;
  const double gap = std::min({x.x - r, c.domain.width - x.x - r, x.y - r, c.domain.height - x.y - r});
  if (gap >= c.dx() * (1.0 - kSlack)) return;
  const std::string key = fmt::format("bodies.{}.center", i);
  const std::string what =
      gap < -kSlack
          ? fmt::format("reaches outside the box [0, {}] x [0, {}]", c.domain.width, c.domain.height)
      : gap <= kSlack
          ? std::string("touches a wall")
          : fmt::format("is {:.4g} from a wall, closer than one particle spacing dx = {:.4g}", gap, c.dx());
  throw InputError(located(
      origins, key, fmt::format("{} = {}: the body of diameter {} {}", key, show(x), body.diameter, what)));
}

void check_apart(const Case& c, std::size_t j, std::size_t i, const Origins& origins) {
  const BodyConfig& a = c.bodies[j];
  const BodyConfig& b = c.bodies[i];
  const double gap = norm(b.center - a.center) - 0.5 * (a.diameter + b.diameter);
  if (gap >= c.dx() * (1.0 - kSlack)) return;
  const std::string key = fmt::format("bodies.{}.center", i);
  const std::string what = gap <= kSlack ? std::string("overlaps")
                                         : fmt::format("is {:.4g}, less than dx = {:.4g}, from", gap, c.dx());
  throw InputError(located(
      origins, key,
      fmt::format("{} = {}: the body {} body {} at {}", key, show(b.center), what, j, show(a.center))));
}

void check_bodies(const Case& c, const Origins& origins) {
  if (c.bodies.empty()) throw InputError("bodies: the case has no body; add a [[bodies]] table");
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const std::string shape_key = fmt::format("bodies.{}.shape", i);
    parse_variant(shape_names, c.bodies[i].shape, shape_key);
    check_inside_box(c, i, origins);
    for (std::size_t j = 0; j < i; ++j) check_apart(c, j, i, origins);
  }
}

void check(const Case& c, const Origins& origins) {
  check_ranges(c, origins);
  check_bodies(c, origins);
}

toml::table parse_document(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(located(origin_of(e.source()), fmt::format("malformed TOML: {}", e.description())));
  }
}

Case read_case(std::string_view text, const std::string& source, const std::vector<std::string>& overrides,
               std::string name) {
  toml::table root = parse_document(text, source);
  for (const std::string& assignment : overrides) apply_set(root, assignment);
  Origins origins;
  Case c = convert(root, origins);
  c.name = std::move(name);
  check(c, origins);
  return c;
}

}  // namespace

Case read_case_file(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::error_code error;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, error) || !in)
    throw InputError(fmt::format("cannot open case file \"{}\"", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return read_case(text.str(), path.string(), overrides, path.stem().string());
}

Case read_case_string(std::string_view toml_text, const std::vector<std::string>& overrides,
                      std::string name) {
  const std::string source = name;
  return read_case(toml_text, source, overrides, std::move(name));
}

void validate(const Case& c) { check(c, Origins{}); }

std::string describe_keys() {
  Case defaults;
  defaults.bodies.emplace_back();
  std::string out =
      "Case file keys: lengths in disk diameters d, times in sqrt(d/g), velocities in sqrt(g d).\n"
      "Any key can be set from the command line: --set numerics.resolution=12, --set "
      "bodies.0.center=[3,16].\n";
  std::string_view section;
  for (const KeySpec& spec : keys()) {
    if (spec.section != section) {
      section = spec.section;
      out += section == "bodies" ? "\n[[bodies]]  (one table per body, at least one)\n"
                                 : fmt::format("\n[{}]\n", section);
    }
    std::string details = spec.type;
    if (!spec.units.empty()) details += fmt::format(" [{}]", spec.units);
    if (spec.range) details += ", " + spec.range->text();
    out += fmt::format("  {} = {}\n      {}: {}\n", key_path(spec, "N"), spec.show(defaults, 0), details,
                       spec.meaning);
    for (const auto& [name, meaning] : spec.variants)
      if (spec.covers.empty())
        out += fmt::format("        {:<18} {}\n", fmt::format("\"{}\"", name), meaning);
  }
  return out;
}

std::vector<std::string> key_names() {
  std::vector<std::string> names;
  for (const KeySpec& spec : keys()) names.push_back(key_path(spec, "N"));
  return names;
}

}  // namespace isph
