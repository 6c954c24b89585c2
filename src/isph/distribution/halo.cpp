#include "isph/distribution/halo.hpp"

#include <algorithm>
#include <array>
#include <limits>

namespace isph {

namespace {

// The squared distance from p to the box [lo, hi]; 0 inside it.
template <int D>
double box_gap2(Vec<D> p, const double* lo, const double* hi) {
  double g2 = 0.0;
  for (int k = 0; k < D; ++k) {
    const double g = std::max({lo[k] - p[k], p[k] - hi[k], 0.0});
    g2 += g * g;
  }
  return g2;
}

// f(image) for the images of p shifted by -1, 0 or +1 period along each periodic axis (p itself first).
template <int D, class F>
void for_each_image(Vec<D> p, const Domain<D>& domain, F&& f) {
  constexpr int images = D == 2 ? 9 : 27;
  for (int c = 0; c < images; ++c) {
    const int code = (c + images / 2) % images;  // 0 shifts in every axis comes first
    Vec<D> image = p;
    bool exists = true;
    for (int k = 0, rest = code; k < D; ++k, rest /= 3) {
      const int shift = rest % 3 - 1;
      if (shift == 0) continue;
      exists = exists && domain.periodic(k);
      image[k] += shift * domain.length(k);
    }
    if (exists) f(image);
  }
}

}  // namespace

template <int D>
void Halo<D>::build(ParticleSet<D>& particles, const Domain<D>& domain, double radius, MPI_Comm comm) {
  int ranks = 0, rank = 0;
  MPI_Comm_size(comm, &ranks);
  MPI_Comm_rank(comm, &rank);
  owned_ = particles.size();
  const std::vector<Vec<D>>& position = particles.position;
  // 1. Every rank's box of its own particles, [lo, hi] (lo > hi for none).
  std::array<double, 2 * D> box;
  std::fill(box.begin(), box.begin() + D, std::numeric_limits<double>::infinity());
  std::fill(box.begin() + D, box.end(), -std::numeric_limits<double>::infinity());
  for (const Vec<D>& p : position)
    for (int k = 0; k < D; ++k) {
      box[k] = std::min(box[k], p[k]);
      box[D + k] = std::max(box[D + k], p[k]);
    }
  boxes_.resize(2 * D * static_cast<std::size_t>(ranks));
  MPI_Allgather(box.data(), 2 * D, MPI_DOUBLE, boxes_.data(), 2 * D, MPI_DOUBLE, comm);
  auto lo = [&](int r) { return boxes_.data() + 2 * D * r; };
  auto hi = [&](int r) { return boxes_.data() + 2 * D * r + D; };

  // 2. The candidates: own particles with an image within the radius of another rank's box (a hair more, so
  // that rounding cannot drop one; the receiver decides).
  const double reach2 = radius * radius * (1.0 + 1e-9);
  candidates_.send_index.clear();
  candidates_.send_count.assign(ranks, 0);
  for (int r = 0; r < ranks; ++r) {
    if (r == rank || lo(r)[0] > hi(r)[0]) continue;
    for (std::size_t i = 0; i < position.size(); ++i) {
      bool near = false;
      for_each_image(position[i], domain,
                     [&](Vec<D> image) { near = near || box_gap2(image, lo(r), hi(r)) < reach2; });
      if (!near) continue;
      candidates_.send_index.push_back(static_cast<std::int32_t>(i));
      ++candidates_.send_count[r];
    }
  }
  offsets_of(candidates_.send_count, candidates_.send_offset);
  exchange_counts(candidates_, comm);
  exchange_field(position, candidates_, candidate_position_, bytes_, comm);

  // 3. Each receiver keeps a candidate within the radius of one of its own particles: the cell grid over its
  // box (grown by the radius) is searched around each image of the candidate that comes near the box, the
  // distance always the domain's separation.
  keep_.assign(candidate_position_.size(), 0);
  if (!position.empty()) {
    const Vec<D> grid_lo = make_vec<D>([&](int k) { return lo(rank)[k] - radius; });
    const Vec<D> grid_hi = make_vec<D>([&](int k) { return hi(rank)[k] + radius; });
    grid_.reset(grid_lo, grid_hi, radius);
    grid_.bin(position);
  }
  const double radius2 = radius * radius;
  for (std::size_t c = 0; c < candidate_position_.size() && !position.empty(); ++c) {
    const Vec<D> p = candidate_position_[c];
    bool within = false;
    for_each_image(p, domain, [&](Vec<D> image) {
      if (within || box_gap2(image, lo(rank), hi(rank)) >= reach2) return;
      grid_.for_each_near(image, [&](std::int32_t j) {
        within = within || norm2(domain.separation(p, position[j])) < radius2;
      });
    });
    keep_[c] = within ? 1 : 0;
  }

  // 4. The verdicts go back to the senders, whose send lists are the candidates kept.
  reverse_plan(candidates_, answers_);
  exchange_field(keep_, answers_, kept_, bytes_, comm);
  plan_.send_index.clear();
  plan_.send_count.assign(ranks, 0);
  plan_.recv_count.assign(ranks, 0);
  for (int r = 0; r < ranks; ++r) {
    for (int k = candidates_.send_offset[r]; k < candidates_.send_offset[r] + candidates_.send_count[r]; ++k)
      if (kept_[k]) {
        plan_.send_index.push_back(candidates_.send_index[k]);
        ++plan_.send_count[r];
      }
    for (int k = candidates_.recv_offset[r]; k < candidates_.recv_offset[r] + candidates_.recv_count[r]; ++k)
      plan_.recv_count[r] += keep_[k];
  }
  offsets_of(plan_.send_count, plan_.send_offset);
  offsets_of(plan_.recv_count, plan_.recv_offset);

  // 5. The copies, every field, after the own particles.
  exchange_particles(particles, plan_, particles, bytes_, comm, owned_);
}

template <int D>
void Halo<D>::refresh(ParticleSet<D>& particles, std::span<const std::string_view> fields, MPI_Comm comm) {
  exchange_fields(particles, plan_, particles, fields, bytes_, comm, owned_);
}

template class Halo<2>;
template class Halo<3>;

}  // namespace isph
