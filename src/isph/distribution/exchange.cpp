#include "isph/distribution/exchange.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace isph {

void offsets_of(const std::vector<int>& count, std::vector<int>& offset) {
  offset.resize(count.size());
  std::exclusive_scan(count.begin(), count.end(), offset.begin(), 0);
}

void exchange_counts(ExchangePlan& plan, MPI_Comm comm) {
  plan.recv_count.resize(plan.send_count.size());
  MPI_Alltoall(plan.send_count.data(), 1, MPI_INT, plan.recv_count.data(), 1, MPI_INT, comm);
  offsets_of(plan.recv_count, plan.recv_offset);
}

void plan_by_destination(const std::vector<int>& destination, ExchangePlan& plan, MPI_Comm comm) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  plan.send_count.assign(ranks, 0);
  for (const int r : destination) {
    if (r < 0 || r >= ranks)
      throw std::invalid_argument("a particle's destination rank " + std::to_string(r) + " is not in [0, " +
                                  std::to_string(ranks) + ")");
    ++plan.send_count[r];
  }
  offsets_of(plan.send_count, plan.send_offset);
  // A counting sort: send_offset serves as each rank's cursor, then is put back.
  plan.send_index.resize(destination.size());
  for (std::size_t i = 0; i < destination.size(); ++i)
    plan.send_index[plan.send_offset[destination[i]]++] = static_cast<std::int32_t>(i);
  for (int r = 0; r < ranks; ++r) plan.send_offset[r] -= plan.send_count[r];
  exchange_counts(plan, comm);
}

void reverse_plan(const ExchangePlan& plan, ExchangePlan& back) {
  back.send_index.resize(plan.received());
  std::iota(back.send_index.begin(), back.send_index.end(), 0);
  back.send_count = plan.recv_count;
  back.send_offset = plan.recv_offset;
  back.recv_count = plan.send_count;
  back.recv_offset = plan.send_offset;
}

template <int D>
void exchange_particles(const ParticleSet<D>& from, const ExchangePlan& plan, ParticleSet<D>& to,
                        std::vector<std::byte>& buffer, MPI_Comm comm, std::size_t at) {
  for_each_field_pair(
      from, to, [&](std::string_view, const auto& a, auto& b) { exchange_field(a, plan, b, buffer, comm, at); });
}

template <int D>
void exchange_fields(const ParticleSet<D>& from, const ExchangePlan& plan, ParticleSet<D>& to,
                     std::span<const std::string_view> names, std::vector<std::byte>& buffer, MPI_Comm comm,
                     std::size_t at) {
  std::size_t known = 0;  // checked before anything is sent, so that no rank is left waiting
  to.for_each_field([&](std::string_view name, const auto&, bool) {
    known += static_cast<std::size_t>(std::count(names.begin(), names.end(), name));
  });
  if (known != names.size())
    throw std::invalid_argument("exchange_fields: a name that is not a field of the particle set");
  for_each_field_pair(from, to, [&](std::string_view name, const auto& a, auto& b) {
    if (std::find(names.begin(), names.end(), name) != names.end()) exchange_field(a, plan, b, buffer, comm, at);
  });
}

template void exchange_particles(const ParticleSet<2>&, const ExchangePlan&, ParticleSet<2>&,
                                 std::vector<std::byte>&, MPI_Comm, std::size_t);
template void exchange_particles(const ParticleSet<3>&, const ExchangePlan&, ParticleSet<3>&,
                                 std::vector<std::byte>&, MPI_Comm, std::size_t);
template void exchange_fields(const ParticleSet<2>&, const ExchangePlan&, ParticleSet<2>&,
                              std::span<const std::string_view>, std::vector<std::byte>&, MPI_Comm, std::size_t);
template void exchange_fields(const ParticleSet<3>&, const ExchangePlan&, ParticleSet<3>&,
                              std::span<const std::string_view>, std::vector<std::byte>&, MPI_Comm, std::size_t);

}  // namespace isph
