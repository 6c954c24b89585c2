#pragma once
// Sending particles between MPI ranks: a plan (which local particles go to which rank, and how many come from
// each) and the exchange along it of one field, or of the fields of a particle set through its registry. A
// field travels as bytes, so every trivially copyable field type of the registry goes without being named.
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "isph/particles/particle_set.hpp"

namespace isph {

// Who sends what to whom, in particles. Rank r gets send_index[send_offset[r] .. + send_count[r]) (local
// indices); what rank r sends here lands in [recv_offset[r], + recv_count[r]) of the receiving field.
struct ExchangePlan {
  std::vector<std::int32_t> send_index;
  std::vector<int> send_count, send_offset, recv_count, recv_offset;

  std::size_t received() const {  // the particles that arrive here
    return recv_offset.empty() ? 0 : static_cast<std::size_t>(recv_offset.back()) + recv_count.back();
  }
};

// The offsets of the counts: offset[0] = 0, offset[r + 1] = offset[r] + count[r].
void offsets_of(const std::vector<int>& count, std::vector<int>& offset);
// Fills the receive side of `plan` from its send counts (one MPI_Alltoall).
void exchange_counts(ExchangePlan& plan, MPI_Comm comm);
// The plan that sends local particle i to rank destination[i], each rank's in ascending i.
void plan_by_destination(const std::vector<int>& destination, ExchangePlan& plan, MPI_Comm comm);
// The plan that answers `plan`: each received particle back to its sender, in the order it came.
void reverse_plan(const ExchangePlan& plan, ExchangePlan& back);

// to[at ..] = from[send_index] of every rank along `plan`, grouped by source rank (one MPI_Alltoallv), `to`
// then holding at + plan.received() entries (its first `at` kept); `buffer` is storage kept between calls.
// `from` and `to` may be one vector (a rank's own particles sent into the copies after them).
template <class T>
void exchange_field(const std::vector<T>& from, const ExchangePlan& plan, std::vector<T>& to,
                    std::vector<std::byte>& buffer, MPI_Comm comm, std::size_t at = 0) {
  static_assert(std::is_trivially_copyable_v<T>, "a field travels as bytes");
  const std::size_t n = plan.send_index.size();
  buffer.resize(n * sizeof(T));
  for (std::size_t k = 0; k < n; ++k)
    std::memcpy(buffer.data() + k * sizeof(T), &from[plan.send_index[k]], sizeof(T));
  // After the packing (`from` may be `to`). A field that grows takes 1/16 more room than it needs, not the
  // double that vector's own growth would give it: the halo's copies, appended every step, change in number.
  const std::size_t size = at + plan.received();
  if (size > to.capacity()) to.reserve(size + size / 16);
  to.resize(size);
  MPI_Datatype type;
  MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &type);
  MPI_Type_commit(&type);
  MPI_Alltoallv(buffer.data(), plan.send_count.data(), plan.send_offset.data(), type, to.data() + at,
                plan.recv_count.data(), plan.recv_offset.data(), type, comm);
  MPI_Type_free(&type);
}

// f(name, field of a, the same field of b) for every field of the registry, in its order.
template <int D, class F>
void for_each_field_pair(const ParticleSet<D>& a, ParticleSet<D>& b, F&& f) {
  b.for_each_field([&](std::string_view name, auto& to, bool) {
    a.for_each_field([&](std::string_view from_name, const auto& from, bool) {
      if constexpr (std::is_same_v<std::remove_cvref_t<decltype(from)>, std::remove_cvref_t<decltype(to)>>)
        if (from_name == name) f(name, from, to);
    });
  });
}

// Exchanges every field of `from` along `plan` into `to` from particle `at` on (`to` then holds
// at + plan.received() particles, its first `at` kept); `from` may be `to`.
template <int D>
void exchange_particles(const ParticleSet<D>& from, const ExchangePlan& plan, ParticleSet<D>& to,
                        std::vector<std::byte>& buffer, MPI_Comm comm, std::size_t at = 0);
// Exchanges the named fields alone; the other fields of `to` are left as they are (of the same size). An
// unknown name is an std::invalid_argument. Every rank must name the same fields.
template <int D>
void exchange_fields(const ParticleSet<D>& from, const ExchangePlan& plan, ParticleSet<D>& to,
                     std::span<const std::string_view> names, std::vector<std::byte>& buffer, MPI_Comm comm,
                     std::size_t at = 0);

}  // namespace isph
