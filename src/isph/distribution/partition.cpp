#include "isph/distribution/partition.hpp"

#include <zoltan.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace isph {

namespace {

// What Zoltan's query functions see: this rank's positions and the global id of its first particle.
template <int D>
struct Cloud {
  const std::vector<Vec<D>>* positions;
  ZOLTAN_ID_TYPE first_id;
};

template <int D>
int count_of(void* data, int* error) {
  *error = ZOLTAN_OK;
  return static_cast<int>(static_cast<Cloud<D>*>(data)->positions->size());
}

// The global and local ids of the particles, each weighed one (the particle count).
template <int D>
void list_of(void* data, int, int, ZOLTAN_ID_PTR global, ZOLTAN_ID_PTR local, int weights, float* weight,
             int* error) {
  const auto& cloud = *static_cast<Cloud<D>*>(data);
  for (std::size_t i = 0; i < cloud.positions->size(); ++i) {
    global[i] = cloud.first_id + static_cast<ZOLTAN_ID_TYPE>(i);
    local[i] = static_cast<ZOLTAN_ID_TYPE>(i);
    for (int w = 0; w < weights; ++w) weight[i * weights + w] = 1.0f;
  }
  *error = ZOLTAN_OK;
}

template <int D>
int dimension_of(void*, int* error) {
  *error = ZOLTAN_OK;
  return D;
}

template <int D>
void coordinates_of(void* data, int, int, int count, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR local, int, double* xyz,
                    int* error) {
  const auto& positions = *static_cast<Cloud<D>*>(data)->positions;
  for (int k = 0; k < count; ++k)
    for (int d = 0; d < D; ++d) xyz[k * D + d] = positions[local[k]][d];
  *error = ZOLTAN_OK;
}

void check(int status, const char* what) {
  if (status == ZOLTAN_FATAL || status == ZOLTAN_MEMERR)
    throw std::runtime_error(std::string("Zoltan failed in ") + what);
}

}  // namespace

template <int D>
Partitioner<D>::Partitioner(MPI_Comm comm, PartitionMethod method) : comm_(comm) {
  float version = 0.0f;
  check(Zoltan_Initialize(0, nullptr, &version), "Zoltan_Initialize");
  zoltan_ = Zoltan_Create(comm);
  if (!zoltan_) throw std::runtime_error("Zoltan_Create failed");
  Zoltan_Set_Param(zoltan_, "DEBUG_LEVEL", "0");
  Zoltan_Set_Param(zoltan_, "LB_METHOD", method == PartitionMethod::rcb ? "RCB" : "HSFC");
  Zoltan_Set_Param(zoltan_, "LB_APPROACH", "PARTITION");
  Zoltan_Set_Param(zoltan_, "NUM_GID_ENTRIES", "1");
  Zoltan_Set_Param(zoltan_, "NUM_LID_ENTRIES", "1");
  Zoltan_Set_Param(zoltan_, "OBJ_WEIGHT_DIM", "1");
  Zoltan_Set_Param(zoltan_, "IMBALANCE_TOL", "1.01");  // Zoltan's default, 1.1, is the repartition threshold
  Zoltan_Set_Param(zoltan_, "RETURN_LISTS", "PARTS");  // every particle's new part, moving or not
  Zoltan_Set_Param(zoltan_, "KEEP_CUTS", "1");         // for locate(): the parts as regions of space
}

template <int D>
Partitioner<D>::~Partitioner() {
  Zoltan_Destroy(&zoltan_);
}

template <int D>
void Partitioner<D>::assign(const std::vector<Vec<D>>& positions, std::vector<int>& owner) {
  int rank = 0;
  MPI_Comm_rank(comm_, &rank);
  unsigned long long count = positions.size(), first = 0;
  MPI_Exscan(&count, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
  if (rank == 0) first = 0;  // MPI_Exscan leaves rank 0's result undefined
  Cloud<D> cloud{&positions, static_cast<ZOLTAN_ID_TYPE>(first)};
  Zoltan_Set_Num_Obj_Fn(zoltan_, count_of<D>, &cloud);
  Zoltan_Set_Obj_List_Fn(zoltan_, list_of<D>, &cloud);
  Zoltan_Set_Num_Geom_Fn(zoltan_, dimension_of<D>, &cloud);
  Zoltan_Set_Geom_Multi_Fn(zoltan_, coordinates_of<D>, &cloud);

  int changes = 0, global_entries = 0, local_entries = 0, imports = 0, exports = 0;
  ZOLTAN_ID_PTR import_global = nullptr, import_local = nullptr, export_global = nullptr,
                export_local = nullptr;
  int *import_rank = nullptr, *import_part = nullptr, *export_rank = nullptr, *export_part = nullptr;
  check(Zoltan_LB_Partition(zoltan_, &changes, &global_entries, &local_entries, &imports, &import_global,
                            &import_local, &import_rank, &import_part, &exports, &export_global,
                            &export_local, &export_rank, &export_part),
        "Zoltan_LB_Partition");
  owner.assign(positions.size(), rank);  // what the lists leave out stays
  for (int k = 0; k < exports; ++k) owner[export_local[k]] = export_rank[k];
  Zoltan_LB_Free_Part(&import_global, &import_local, &import_rank, &import_part);
  Zoltan_LB_Free_Part(&export_global, &export_local, &export_rank, &export_part);
}

template <int D>
void Partitioner<D>::locate(const std::vector<Vec<D>>& positions, std::vector<int>& owner) const {
  owner.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    std::array<double, D> xyz;
    for (int k = 0; k < D; ++k) xyz[k] = positions[i][k];
    check(Zoltan_LB_Point_Assign(zoltan_, xyz.data(), &owner[i]), "Zoltan_LB_Point_Assign");
  }
}

double imbalance(std::size_t count, MPI_Comm comm) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  unsigned long long local = count, largest = 0, total = 0;
  MPI_Allreduce(&local, &largest, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, comm);
  MPI_Allreduce(&local, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  if (total == 0) return 0.0;
  return static_cast<double>(largest) * ranks / static_cast<double>(total) - 1.0;
}

double imbalance(const std::vector<int>& owner, MPI_Comm comm) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  std::vector<unsigned long long> counts(ranks, 0);
  for (const int r : owner) ++counts[r];
  unsigned long long mine = 0;  // this rank's part: the counts of every rank's particles it will own
  MPI_Reduce_scatter_block(counts.data(), &mine, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  return imbalance(static_cast<std::size_t>(mine), comm);
}

template class Partitioner<2>;
template class Partitioner<3>;

}  // namespace isph
