#include "isph/output/body_means.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <utility>

namespace isph {

BodyMeans::BodyMeans(double window_start, std::vector<BodyState> initial)
    : window_start_(window_start), sums_(initial.size()), last_(std::move(initial)) {}

void BodyMeans::add(const StepRecord& r) {
  if (r.bodies.size() != last_.size() || r.loads.size() != last_.size()) {
    throw std::invalid_argument(
        fmt::format("body means: a step record with {} bodies and {} fluid loads for {}", r.bodies.size(),
                    r.loads.size(), last_.size()));
  }
  last_ = r.bodies;
  if (r.t < window_start_) return;
  weight_ += r.dt;
  for (std::size_t k = 0; k < sums_.size(); ++k) {
    BodyMotionMeans& s = sums_[k];
    s.force += r.dt * r.loads[k].force;
    s.torque += r.dt * r.loads[k].torque;
    s.velocity += r.dt * r.bodies[k].velocity;
    s.omega += r.dt * r.bodies[k].omega;
  }
}

std::vector<BodySummary> BodyMeans::summary() const {
  std::vector<BodySummary> out(last_.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].final_centre = last_[k].centre;
    out[k].final_theta = last_[k].theta;
    out[k].final_velocity = last_[k].velocity;
    out[k].final_omega = last_[k].omega;
    if (weight_ > 0.0) {
      const BodyMotionMeans& s = sums_[k];
      const double w = 1.0 / weight_;
      out[k].means = BodyMotionMeans{w * s.force, w * s.torque, w * s.velocity, w * s.omega};
    }
  }
  return out;
}

std::vector<double> BodyMeans::saved() const {
  std::vector<double> v{window_start_, weight_};
  for (std::size_t k = 0; k < sums_.size(); ++k) {
    const BodyMotionMeans& s = sums_[k];
    const BodyState& b = last_[k];
    v.insert(v.end(), {s.force.x, s.force.y, s.torque, s.velocity.x, s.velocity.y, s.omega, b.centre.x,
                       b.centre.y, b.velocity.x, b.velocity.y, b.theta, b.omega});
  }
  return v;
}

BodyMeans BodyMeans::restored(const std::vector<double>& v) {
  constexpr std::size_t per_body = 12;
  if (v.size() < 2 || (v.size() - 2) % per_body != 0)
    throw std::invalid_argument(fmt::format("body means: {} numbers do not make a saved state", v.size()));
  const std::size_t bodies = (v.size() - 2) / per_body;
  BodyMeans m(v[0], std::vector<BodyState>(bodies));
  m.weight_ = v[1];
  for (std::size_t k = 0; k < bodies; ++k) {
    const double* x = v.data() + 2 + per_body * k;
    m.sums_[k] = BodyMotionMeans{{x[0], x[1]}, x[2], {x[3], x[4]}, x[5]};
    m.last_[k] = BodyState{{x[6], x[7]}, {x[8], x[9]}, x[10], x[11]};
  }
  return m;
}

BodySummary in_physical_units(const BodySummary& b, const PhysicalScales& s) {
  const double L = s.length, U = s.velocity_scale(), rate = s.rate_scale();
  BodySummary p = b;
  if (b.means) p.means = BodyMotionMeans{s.force_scale() * b.means->force, s.torque_scale() * b.means->torque,
                                         U * b.means->velocity, rate * b.means->omega};
  p.final_centre = L * b.final_centre;
  p.final_velocity = U * b.final_velocity;
  p.final_omega = rate * b.final_omega;
  p.body_force = s.force_scale() * b.body_force;
  p.diameter = L * b.diameter;
  return p;
}

}  // namespace isph
