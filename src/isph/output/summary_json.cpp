#include "isph/output/summary_json.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>

#include "isph/output/atomic_file.hpp"

namespace isph {
namespace {

// Shortest round-trip form; JSON has no NaN or infinity, so those become null.
std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string json_number(const std::optional<double>& v) { return v ? json_number(*v) : "null"; }

std::string json_phase_seconds(const PhaseTimes& t) {
  return fmt::format(R"({{"neighbours":{},"operators":{},"assembly":{},"solve":{},"output":{}}})",
                     json_number(t.neighbours), json_number(t.operators), json_number(t.assembly),
                     json_number(t.solve), json_number(t.output));
}

// The names of the units of each scale (model/fluid.hpp unit_names).
std::string json_units(UnitSystem system, int dimension) {
  const UnitNames u = unit_names(system, dimension);
  return fmt::format(
      R"({{"system":{},"length":{},"time":{},"velocity":{},"rate":{},"force":{},"torque":{},"energy":{},)"
      R"("pressure":{}}})",
      json_string(name_of(unit_system_names, system)), json_string(u.length), json_string(u.time),
      json_string(u.velocity), json_string(u.rate), json_string(u.force), json_string(u.torque),
      json_string(u.energy), json_string(u.pressure));
}

// The scales that convert the outputs back to the physical units of the case ([physical]), or null; a
// force, a torque and an energy are per unit depth in 2D.
std::string json_scales(const std::optional<PhysicalScales>& s, int dimension) {
  if (!s) return "null";
  return fmt::format(
      R"({{"length":{},"velocity":{},"time":{},"density":{},"viscosity":{},"pressure":{},"rate":{},)"
      R"("force":{},"torque":{},"energy":{},"units":{}}})",
      json_number(s->length), json_number(s->velocity_scale()), json_number(s->time_scale()),
      json_number(s->density), json_number(s->viscosity), json_number(s->pressure_scale()),
      json_number(s->rate_scale()), json_number(s->force_scale(dimension)), json_number(s->torque_scale(dimension)),
      json_number(s->torque_scale(dimension)), json_units(s->units, dimension));
}

template <int D>
std::string json_value(Vec<D> v) {
  std::string out = "[";
  for (int k = 0; k < D; ++k) out.append(k > 0 ? "," : "").append(json_number(v[k]));
  return out.append("]");
}
std::string json_value(double v) { return json_number(v); }
std::string json_value(const Quaternion& q) {
  return fmt::format("[{},{},{},{}]", json_number(q.w), json_number(q.x), json_number(q.y), json_number(q.z));
}

// One body's entry of "bodies": the means over the summary's window (null when no step fell in it), its
// final centre, orientation (the angle theta in 2D, the quaternion [w, x, y, z] in 3D) and motion, its size
// and its particle Reynolds number.
template <int D>
std::string json_body(std::size_t index, const BodySummary<D>& b, double reynolds) {
  const auto& m = b.means;
  return fmt::format(
      R"({{"index":{},"mean_force":{},"mean_torque":{},"mean_velocity":{},"mean_omega":{},"final_centre":{},)"
      R"("{}":{},"final_velocity":{},"final_omega":{},"body_force":{},"diameter":{},)"
      R"("particle_reynolds":{}}})",
      index, m ? json_value(m->force) : "null", m ? json_value(m->torque) : "null",
      m ? json_value(m->velocity) : "null", m ? json_value(m->omega) : "null", json_value(b.final_centre),
      D == 2 ? "final_theta" : "final_orientation", json_value(b.final_orientation), json_value(b.final_velocity),
      json_value(b.final_omega), json_value(b.body_force), json_number(b.diameter),
      json_number(b.particle_reynolds(reynolds)));
}

template <int D>
std::string json_bodies(const std::vector<BodySummary<D>>& bodies, double reynolds) {
  std::string out = "[";
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    if (k > 0) out += ',';
    out += json_body(k, bodies[k], reynolds);
  }
  return out + "]";
}

// The paper's t and u_y at y = 6 (Table 2) are the crossing's where the case's crossing height is 6.
template <int D>
std::optional<double> at_y6(const RunSummary<D>& s, const std::optional<double>& v) {
  return s.crossing_height == 6.0 ? v : std::nullopt;
}

}  // namespace

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          fmt::format_to(std::back_inserter(out), "\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;  // UTF-8 passes through unchanged
        }
    }
  }
  return out + '"';
}

template <int D>
std::string summary_json(const RunSummary<D>& s) {
  std::string out = "{";
  auto key = [&out](std::string_view name, std::string_view value) {
    if (out.size() > 1) out += ',';
    fmt::format_to(std::back_inserter(out), "\"{}\":{}", name, value);
  };
  key("case", json_string(s.case_name));
  key("dimension", fmt::format("{}", s.dimension));
  key("status", json_string(s.status));
  key("failure", s.failure.empty() ? "null" : json_string(s.failure));
  key("signal", s.signal ? fmt::format("{}", s.signal) : "null");
  key("resumed_from_step", s.resumed_from ? fmt::format("{}", *s.resumed_from) : "null");
  key("particles", fmt::format("{}", s.particles));
  key("solid_particles", fmt::format("{}", s.solid_particles));
  key("ranks", fmt::format("{}", s.ranks));
  key("rank_particles", fmt::format("[{}, {}]", s.rank_particles_min, s.rank_particles_max));
  key("resolution", json_number(s.resolution));
  key("reynolds", json_number(s.reynolds));
  key("scales", json_scales(s.physical, s.dimension));
  key("steps", fmt::format("{}", s.steps));
  key("end_time", json_number(s.end_time));
  key("crossing_height", json_number(s.crossing_height));
  key("t_at_crossing", json_number(s.t_at_crossing));
  key("uy_at_crossing", json_number(s.uy_at_crossing));
  key("t_at_y6", json_number(at_y6(s, s.t_at_crossing)));
  key("uy_at_y6", json_number(at_y6(s, s.uy_at_crossing)));
  key("max_lateral_drift", json_number(s.max_lateral_drift));
  key("wall_seconds", json_number(s.wall_seconds));
  key("particle_steps_per_second", json_number(s.particle_steps_per_second));
  key("ppe_iterations_mean", json_number(s.ppe_iterations_mean));
  key("driving_force_mean", json_number(s.driving_force_mean));
  key("bodies", json_bodies(s.bodies, s.reynolds));
  key("kinetic_energy", json_number(s.kinetic_energy));
  key("u_max", json_number(s.u_max));
  key("phase_seconds", json_phase_seconds(s.times));
  if (s.ranks > 1)
    key("exchange_seconds", fmt::format(R"({{"migration":{},"halo":{},"refresh":{}}})",
                                        json_number(s.exchange.migration), json_number(s.exchange.halo),
                                        json_number(s.exchange.refresh)));
  if (s.ranks > 1)
    key("halo_copies", fmt::format("[{}, {}]", json_number(s.halo_copies_min), json_number(s.halo_copies_max)));
  return out + "}\n";
}

template <int D>
void write_summary_json(const std::filesystem::path& path, const RunSummary<D>& summary) {
  write_file_atomically(path, summary_json(summary));
}

template std::string summary_json(const RunSummary<2>&);
template std::string summary_json(const RunSummary<3>&);
template void write_summary_json(const std::filesystem::path&, const RunSummary<2>&);
template void write_summary_json(const std::filesystem::path&, const RunSummary<3>&);

}  // namespace isph
