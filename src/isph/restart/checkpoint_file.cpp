#include "isph/restart/checkpoint_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <type_traits>

#include "isph/bodies/body_numbers.hpp"
#include "isph/core/errors.hpp"

namespace isph {

namespace {

constexpr std::size_t user_block = 512;
constexpr std::string_view magic = "isph checkpoint";

// One HDF5 identifier, closed by its own close function when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// HDF5 prints its error stack on every failed call unless told not to; isph reports its own messages.
void quiet_hdf5() {
  static const bool quiet = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)quiet;
}

template <class T>
hid_t memory_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
}

std::uint32_t crc_of(const char* data, std::size_t size) {
  return static_cast<std::uint32_t>(crc32_z(0L, reinterpret_cast<const Bytef*>(data), size));
}

std::string header_text(std::uintmax_t bytes, std::uint32_t crc) {
  std::string h = fmt::format("{}\nformat {}\nbytes {}\ncrc32 {:08x}\n", magic, checkpoint_format, bytes, crc);
  h.resize(user_block, '\0');
  return h;
}

// ---- writing

// The file access of a checkpoint: HDF5's MPI-IO driver on the run's ranks where several write one file.
hid_t file_access(CheckpointShare share) {
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
#ifdef H5_HAVE_PARALLEL
  if (share.parts > 1) H5Pset_fapl_mpio(access, MPI_COMM_WORLD, MPI_INFO_NULL);
#else
  (void)share;
#endif
  return access;
}

class Writer {
 public:
  // share: this process's part of the particles; several parts write one file together (MPI-IO).
  Writer(const std::filesystem::path& path, CheckpointShare share, std::size_t own_particles)
      : path_(path), parallel_(share.parts > 1), lead_(share.part == 0), own_(own_particles) {
#ifdef H5_HAVE_PARALLEL
    if (parallel_) {
      unsigned long long mine = own_, before = 0, all = 0;
      MPI_Exscan(&mine, &before, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      MPI_Allreduce(&mine, &all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      offset_ = share.part == 0 ? 0 : before;  // MPI_Exscan leaves rank 0's undefined
      total_ = all;
      H5Pset_dxpl_mpio(transfer_, H5FD_MPIO_COLLECTIVE);
    }
#endif
    if (!parallel_) total_ = own_;
  }

  // A dataset of `total` rows, of which this process writes [offset, offset + count) from `data`.
  template <class T>
  void write(hid_t where, const char* name, const T* data, hsize_t total, hsize_t offset, hsize_t count,
             std::size_t columns) {
    const int rank = columns == 1 ? 1 : 2;
    const hsize_t dims[2] = {total, columns};
    Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
    Handle set(H5Dcreate2(where, name, memory_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    check(set.valid(), name);
    if (!parallel_) {
      check(H5Dwrite(set, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, name);
      return;
    }
    const hsize_t start[2] = {offset, 0}, size[2] = {count, columns};
    Handle memory(H5Screate_simple(rank, size, nullptr), H5Sclose);
    if (count == 0) {
      H5Sselect_none(space);
      H5Sselect_none(memory);
    } else {
      H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, size, nullptr);
    }
    check(H5Dwrite(set, memory_type<T>(), memory, space, transfer_, data) >= 0, name);
  }
  // What is one for the run: rank 0's (its size too), the same on every rank of a serial file.
  template <class T>
  void array(hid_t where, const char* name, const T* data, std::size_t rows, std::size_t columns = 1) {
    const hsize_t total = lead_size(rows);
    write(where, name, data, total, 0, lead_ ? total : 0, columns);
  }
  template <class T>
  void array(hid_t where, const char* name, const std::vector<T>& v) {
    array(where, name, v.data(), v.size());
  }
  // A particle field: this process's rows of the file's.
  template <class T>
  void particle_field(hid_t where, const char* name, const std::vector<T>& v) {
    write(where, name, v.data(), total_, offset_, own_, 1);
  }
  template <int D>
  void particle_field(hid_t where, const char* name, const std::vector<Vec<D>>& v) {
    static_assert(sizeof(Vec<D>) == D * sizeof(double), "Vec<D> is D doubles");
    write(where, name, reinterpret_cast<const double*>(v.data()), total_, offset_, own_, D);
  }
  // A list of texts as one fixed-length string, each ended by a line break: read as it stands by h5dump,
  // and kept out of HDF5's global heap (where variable-length strings live, and which crafted files
  // crash). A text must hold no line break (case values and --set arguments hold none).
  void strings(hid_t where, const char* name, const std::vector<std::string>& v) {
    std::string text;
    for (const auto& s : v) {
      check(s.find('\n') == std::string::npos, name);
      text += s + '\n';
    }
    if (text.empty()) text.push_back('\0');
    text.resize(lead_size(text.size()), '\0');  // rank 0's is written
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, text.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle set(H5Dcreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    check(set.valid(), name);
    if (parallel_ && !lead_) H5Sselect_none(space);
    check(H5Dwrite(set, type, space, space, parallel_ ? hid_t(transfer_) : H5P_DEFAULT, text.data()) >= 0, name);
  }
  template <class T>
  void attribute(hid_t where, const char* name, T value) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(where, name, memory_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    check(a.valid() && H5Awrite(a, memory_type<T>(), &value) >= 0, name);
  }
  void attribute(hid_t where, const char* name, const std::string& value) {
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, std::max<std::size_t>(value.size(), 1));
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::string padded = value;
    padded.resize(std::max<std::size_t>(value.size(), 1), '\0');
    check(a.valid() && H5Awrite(a, type, padded.data()) >= 0, name);
  }
  hid_t group(hid_t where, const char* name) {
    groups_.emplace_back(H5Gcreate2(where, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    check(groups_.back() >= 0, name);
    return groups_.back();
  }
  ~Writer() {
    for (hid_t g : groups_)
      if (g >= 0) H5Gclose(g);
  }
  void check(bool ok, const char* what) const {
    if (!ok) throw std::runtime_error(fmt::format("cannot write checkpoint '{}' ({})", path_.string(), what));
  }

 private:
  // Rank 0's count, which every rank creates a dataset of the run's with (the same on one process).
  hsize_t lead_size(std::size_t mine) const {
    unsigned long long n = mine;
#ifdef H5_HAVE_PARALLEL
    if (parallel_) MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
#endif
    return n;
  }

  std::filesystem::path path_;
  bool parallel_, lead_;
  hsize_t own_, offset_ = 0, total_ = 0;
  Handle transfer_{H5Pcreate(H5P_DATASET_XFER), H5Pclose};
  std::vector<hid_t> groups_;
};

}  // namespace

std::filesystem::path checkpoint_folder(const std::filesystem::path& run_directory) {
  return run_directory / "checkpoints";
}

std::filesystem::path checkpoint_name(std::int64_t step) { return fmt::format("checkpoint_{:010d}.h5", step); }

void seal_checkpoint(std::string& bytes) {
  if (bytes.size() < user_block) return;
  bytes.replace(0, user_block, header_text(bytes.size(), crc_of(bytes.data() + user_block, bytes.size() - user_block)));
}

namespace {

// The CRC-32 of a file's bytes from `offset` on, read a chunk at a time.
std::uint32_t crc_from(std::istream& in, std::size_t offset) {
  in.seekg(static_cast<std::streamoff>(offset));
  std::vector<char> chunk(1 << 20);
  uLong crc = crc32_z(0L, nullptr, 0);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(chunk.data()), static_cast<std::size_t>(in.gcount()));
  }
  return static_cast<std::uint32_t>(crc);
}

// Fills the user block: the file's length and the CRC-32 of what follows it; then syncs the file.
void seal(const std::filesystem::path& path) {
  auto fail = [&](const char* what) {
    throw std::runtime_error(
        fmt::format("cannot write checkpoint '{}' ({}: {})", path.string(), what, std::strerror(errno)));
  };
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size < user_block) fail("reading it back");
  std::uint32_t crc = 0;
  {
    std::ifstream in(path, std::ios::binary);
    crc = crc_from(in, user_block);
    if (in.bad()) fail("reading it back");
  }
  const std::string header = header_text(size, crc);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) fail("opening");
  const bool ok = ::pwrite(fd, header.data(), header.size(), 0) == static_cast<ssize_t>(header.size()) &&
                  ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) fail("sealing");
}

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// ---- reading

// Rows of an array: [first, first + count), or all of them.
struct Rows {
  hsize_t first = 0, count = 0;
  bool all = true;
};

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path) {}

  [[noreturn]] void refuse(const std::string& why) const {
    throw InputError(fmt::format("checkpoint '{}' refused: {}", path_.string(), why));
  }
  bool has(hid_t where, const char* name) const { return H5Lexists(where, name, H5P_DEFAULT) > 0; }

  // A 1-D array (or n x columns) of a numeric type, or the given rows of it; refused unless it is there with
  // that shape (and those rows).
  template <class T>
  std::vector<T> array(hid_t where, const char* name, std::size_t columns = 1, Rows rows = {}) const {
    if (!has(where, name)) refuse(fmt::format("it has no '{}'", name));
    Handle set(H5Dopen2(where, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    Handle type(H5Dget_type(set), H5Tclose);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_ndims(space);
    const bool shaped = rank == (columns == 1 ? 1 : 2) && H5Sget_simple_extent_dims(space, dims, nullptr) == rank &&
                        (columns == 1 || dims[1] == columns);
    const H5T_class_t kind = H5Tget_class(type);
    if (!set.valid() || !shaped || (kind != H5T_FLOAT && kind != H5T_INTEGER))
      refuse(fmt::format("'{}' is not a numeric array of {} column(s)", name, columns));
    if (rows.all) {
      std::vector<T> v(static_cast<std::size_t>(dims[0]) * columns);
      if (!v.empty() && H5Dread(set, memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        refuse(fmt::format("'{}' cannot be read", name));
      return v;
    }
    if (rows.first + rows.count > dims[0])
      refuse(fmt::format("'{}' has {} rows, not {}", name, dims[0], rows.first + rows.count));
    std::vector<T> v(static_cast<std::size_t>(rows.count) * columns);
    const hsize_t start[2] = {rows.first, 0}, size[2] = {rows.count, static_cast<hsize_t>(columns)};
    Handle memory(H5Screate_simple(rank, size, nullptr), H5Sclose);
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, size, nullptr);
    if (!v.empty() && H5Dread(set, memory_type<T>(), memory, space, H5P_DEFAULT, v.data()) < 0)
      refuse(fmt::format("'{}' cannot be read", name));
    return v;
  }
  // The rows of an array (refused where it is none).
  hsize_t length(hid_t where, const char* name) const {
    if (!has(where, name)) refuse(fmt::format("it has no '{}'", name));
    Handle set(H5Dopen2(where, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_ndims(space);
    if (!set.valid() || rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) != rank)
      refuse(fmt::format("'{}' is not an array", name));
    return dims[0];
  }
  template <int D>
  std::vector<Vec<D>> vectors(hid_t where, const char* name, Rows rows = {}) const {
    const std::vector<double> xs = array<double>(where, name, D, rows);
    std::vector<Vec<D>> v(xs.size() / D);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = make_vec<D>([&](int k) { return xs[D * i + k]; });
    return v;
  }
  std::vector<std::string> strings(hid_t where, const char* name) const {
    if (!has(where, name)) refuse(fmt::format("it has no '{}'", name));
    Handle set(H5Dopen2(where, name, H5P_DEFAULT), H5Dclose);
    Handle space(H5Dget_space(set), H5Sclose);
    Handle type(H5Dget_type(set), H5Tclose);
    const std::string text = fixed_text(set.valid(), type, space, fmt::format("'{}'", name), [&](char* buffer) {
      return H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    });
    std::vector<std::string> v;
    for (std::size_t start = 0, end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
      v.push_back(text.substr(start, end - start));
    return v;
  }
  template <class T>
  T attribute(hid_t where, const char* name) const {
    if (H5Aexists(where, name) <= 0) refuse(fmt::format("it has no attribute '{}'", name));
    Handle a(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    Handle space(H5Aget_space(a), H5Sclose);
    Handle type(H5Aget_type(a), H5Tclose);
    T value{};
    const H5T_class_t kind = H5Tget_class(type);
    if (!a.valid() || H5Sget_simple_extent_npoints(space) != 1 || (kind != H5T_FLOAT && kind != H5T_INTEGER) ||
        H5Aread(a, memory_type<T>(), &value) < 0)
      refuse(fmt::format("attribute '{}' is not a number", name));
    return value;
  }
  std::string text_attribute(hid_t where, const char* name) const {
    if (H5Aexists(where, name) <= 0) refuse(fmt::format("it has no attribute '{}'", name));
    Handle a(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    Handle space(H5Aget_space(a), H5Sclose);
    Handle type(H5Aget_type(a), H5Tclose);
    return fixed_text(a.valid(), type, space, fmt::format("attribute '{}'", name),
                      [&](char* buffer) { return H5Aread(a, type, buffer); });
  }
  // One fixed-length text (a dataset's or an attribute's, as `read` reads it into a buffer), up to its
  // first NUL; refused, as `what`, unless it is one.
  template <class Read>
  std::string fixed_text(bool valid, hid_t type, hid_t space, const std::string& what, Read&& read) const {
    if (!valid || H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) != 0 ||
        H5Sget_simple_extent_npoints(space) != 1)
      refuse(what + " is not a text");
    std::string text(H5Tget_size(type), '\0');
    if (text.empty() || read(text.data()) < 0) refuse(what + " cannot be read");
    text.resize(std::strlen(text.c_str()));
    return text;
  }
  hid_t group(hid_t where, const char* name) {
    if (!has(where, name)) refuse(fmt::format("it has no group '{}'", name));
    groups_.emplace_back(H5Gopen2(where, name, H5P_DEFAULT));
    if (groups_.back() < 0) refuse(fmt::format("'{}' is not a group", name));
    return groups_.back();
  }
  ~Reader() {
    for (hid_t g : groups_)
      if (g >= 0) H5Gclose(g);
  }

 private:
  std::filesystem::path path_;
  std::vector<hid_t> groups_;
};

// The user block's lines, checked against the file: refused unless it is complete and undamaged.
void check_seal(const std::filesystem::path& path, const Reader& r) {
  std::ifstream in(path, std::ios::binary);
  if (!in) r.refuse("it cannot be opened");
  std::string header(user_block, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(in.gcount()));
  if (header.size() < magic.size() || header.compare(0, magic.size(), magic) != 0)
    r.refuse("it is not an isph checkpoint");
  int format = 0;
  unsigned long long length = 0;
  unsigned crc = 0;
  header.push_back('\0');
  if (std::sscanf(header.c_str() + magic.size(), "\nformat %d\nbytes %llu\ncrc32 %x\n", &format, &length, &crc) !=
      3)
    r.refuse("its header is damaged");
  if (format != checkpoint_format)
    r.refuse(fmt::format("it has format version {}, this isph reads version {}", format, checkpoint_format));
  const std::uintmax_t size = std::filesystem::file_size(path);
  if (size < length) r.refuse(fmt::format("it is truncated: {} bytes of {}", size, length));
  if (size != length || length < user_block)
    r.refuse(fmt::format("it is {} bytes long, its header says {}", size, length));
  in.clear();
  if (crc_from(in, user_block) != crc) r.refuse("it is corrupt: its CRC-32 checksum does not match its contents");
}

// Every value of RunProgress as an array of doubles, and back.
std::vector<double> values_of(double v) { return {v}; }
std::vector<double> values_of(bool v) { return {v ? 1.0 : 0.0}; }
std::vector<double> values_of(Vec2 v) { return {v.x, v.y}; }
std::vector<double> values_of(const std::optional<double>& v) { return v ? std::vector<double>{*v} : std::vector<double>{}; }
std::vector<double> values_of(const std::vector<double>& v) { return v; }

bool assign(double& v, const std::vector<double>& x) { return x.size() == 1 && (v = x[0], true); }
bool assign(bool& v, const std::vector<double>& x) { return x.size() == 1 && (v = x[0] != 0.0, true); }
bool assign(Vec2& v, const std::vector<double>& x) { return x.size() == 2 && (v = {x[0], x[1]}, true); }
bool assign(std::optional<double>& v, const std::vector<double>& x) {
  if (x.size() > 1) return false;
  v = x.empty() ? std::nullopt : std::optional<double>(x[0]);
  return true;
}
bool assign(std::vector<double>& v, const std::vector<double>& x) { return v = x, true; }

// The pressure solver's memory must be a matrix of as many rows as particles (or none) that the solver
// can take as it stands.
bool fits(const CsrMatrix& m, std::size_t particles) {
  if (m.row_start.empty()) return m.column.empty() && m.value.empty();
  if (m.row_start.size() != particles + 1 || m.row_start.front() != 0) return false;
  for (std::size_t i = 1; i < m.row_start.size(); ++i)
    if (m.row_start[i] < m.row_start[i - 1]) return false;
  if (static_cast<std::size_t>(m.row_start.back()) != m.column.size() || m.column.size() != m.value.size())
    return false;
  for (auto c : m.column)
    if (c < 0 || static_cast<std::size_t>(c) >= particles) return false;
  return true;
}

// The dimension attribute of an open checkpoint; a file without one is 2D (written before 3D runs were).
int dimension_of(hid_t file, const Reader& r) {
  if (H5Aexists(file, "dimension") <= 0) return 2;
  const auto d = r.attribute<std::int32_t>(file, "dimension");
  if (d != 2 && d != 3) r.refuse(fmt::format("its dimension attribute is {}, not 2 or 3", d));
  return d;
}

}  // namespace

template <int D>
void write_checkpoint(const std::filesystem::path& path, const CaseOfRun& case_of, const State<D>& state,
                      const SolverMemory* solver_memory, const RunProgress& run_progress, CheckpointShare share) {
  const SolverMemory none;
  const SolverMemory& memory = solver_memory ? *solver_memory : none;
  quiet_hdf5();
  std::filesystem::path tmp = path;
  tmp += ".tmp";
#ifndef H5_HAVE_PARALLEL
  if (share.parts > 1)
    throw std::runtime_error(fmt::format("cannot write checkpoint '{}' on {} ranks: this isph's HDF5 is not "
                                         "the MPI build (libhdf5-openmpi-dev)", path.string(), share.parts));
#endif
  {
    Handle properties(H5Pcreate(H5P_FILE_CREATE), H5Pclose), access(file_access(share), H5Pclose);
    H5Pset_userblock(properties, user_block);
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, properties, access), H5Fclose);
    Writer w(tmp, share, state.particles.size());  // after the file: its groups are closed first
    w.check(file.valid(), "creating it");
    w.attribute(file, "format", std::int32_t{checkpoint_format});
    w.attribute(file, "dimension", std::int32_t{D});
    w.attribute(file, "case_name", case_of.name);
    w.attribute(file, "time", state.time);
    w.attribute(file, "step", std::int64_t{state.step});
    w.attribute(file, "pinned_id", std::int32_t{state.pinned_id});

    const hid_t case_group = w.group(file, "case");
    std::vector<std::string> keys, values;
    for (const auto& [k, v] : case_of.listing) {
      keys.push_back(k);
      values.push_back(v);
    }
    w.strings(case_group, "keys", keys);
    w.strings(case_group, "values", values);
    w.strings(case_group, "overrides", case_of.overrides);

    const hid_t particles = w.group(file, "particles");
    state.particles.for_each_field([&](std::string_view name, const auto& field, bool) {
      w.particle_field(particles, std::string(name).c_str(), field);
    });

    const hid_t bodies = w.group(file, "bodies");
    std::vector<double> rows;
    for (const auto& b : state.bodies) append_state(rows, b.state);
    w.array(bodies, "state", rows.data(), state.bodies.size(), state_numbers<D>);

    const hid_t solver = w.group(file, "solver");
    w.array(solver, "row_start", memory.hierarchy_matrix.row_start);
    w.array(solver, "column", memory.hierarchy_matrix.column);
    w.array(solver, "value", memory.hierarchy_matrix.value);
    w.attribute(solver, "solves_on_hierarchy", std::int32_t{memory.solves_on_hierarchy});
    w.attribute(solver, "fresh_iterations", std::int32_t{memory.fresh_iterations});

    const hid_t run = w.group(file, "run");
    RunProgress progress = run_progress;  // for_each_value hands out references
    progress.for_each_value([&](const char* name, const auto& value) { w.array(run, name, values_of(value)); });
  }
  if (share.part == 0) {
    seal(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("cannot rename '{}' to '{}': {}", tmp.string(), path.string(), ec.message()));
    sync_directory(path.parent_path());
  }
#ifdef H5_HAVE_PARALLEL
  if (share.parts > 1) MPI_Barrier(MPI_COMM_WORLD);  // every rank returns once the file stands
#endif
}

int checkpoint_dimension(const std::filesystem::path& path) {
  quiet_hdf5();
  Reader r(path);
  check_seal(path, r);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) r.refuse("HDF5 cannot open it");
  return dimension_of(file, r);
}

template <int D>
Checkpoint<D> read_checkpoint(const std::filesystem::path& path, CheckpointShare share) {
  quiet_hdf5();
  Reader r(path);
  check_seal(path, r);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) r.refuse("HDF5 cannot open it");
  if (r.attribute<std::int32_t>(file, "format") != checkpoint_format) r.refuse("its format attribute differs from its header");
  if (const int d = dimension_of(file, r); d != D)
    r.refuse(fmt::format("it is from a run of dimension {}, not {}", d, D));

  Checkpoint<D> c;
  c.case_of.name = r.text_attribute(file, "case_name");
  c.state.time = r.attribute<double>(file, "time");
  c.state.step = r.attribute<std::int64_t>(file, "step");
  c.state.pinned_id = r.attribute<std::int32_t>(file, "pinned_id");

  const hid_t case_group = r.group(file, "case");
  const auto keys = r.strings(case_group, "keys"), values = r.strings(case_group, "values");
  if (keys.size() != values.size()) r.refuse("its case has more keys than values, or fewer");
  for (std::size_t k = 0; k < keys.size(); ++k) c.case_of.listing.emplace_back(keys[k], values[k]);
  c.case_of.overrides = r.strings(case_group, "overrides");

  const hid_t particles = r.group(file, "particles");
  const hsize_t n = r.length(particles, "position");
  if (n == 0) r.refuse("it holds no particles");
  Rows share_rows;  // this share's: [part n / parts, (part + 1) n / parts)
  if (share.parts > 1) {
    const auto bound = [&](int part) { return n * static_cast<hsize_t>(part) / static_cast<hsize_t>(share.parts); };
    share_rows = {bound(share.part), bound(share.part + 1) - bound(share.part), false};
  }
  c.state.particles.for_each_field([&](std::string_view name, auto& field, bool) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    const std::string key(name);
    if (const hsize_t length = r.length(particles, key.c_str()); length != n)
      r.refuse(fmt::format("particle field '{}' has {} entries, position {}", key, length, n));
    if constexpr (std::is_same_v<T, Vec<D>>)
      field = r.template vectors<D>(particles, key.c_str(), share_rows);
    else
      field = r.array<T>(particles, key.c_str(), 1, share_rows);
  });

  const hid_t bodies = r.group(file, "bodies");
  const std::vector<double> rows = r.array<double>(bodies, "state", state_numbers<D>);
  c.state.bodies.resize(rows.size() / state_numbers<D>);
  const double* x = rows.data();
  for (auto& body : c.state.bodies) body.state = read_state<D>(x);
  for (auto phase : c.state.particles.phase)
    if (phase < fluid_phase || phase >= static_cast<std::int32_t>(c.state.bodies.size()))
      r.refuse(fmt::format("a particle has phase {} with {} bodies", phase, c.state.bodies.size()));

  const hid_t solver = r.group(file, "solver");
  if (share.parts == 1) {  // a share continues with a hierarchy of its ranks' own
    c.solver.hierarchy_matrix.row_start = r.array<std::int32_t>(solver, "row_start");
    c.solver.hierarchy_matrix.column = r.array<std::int32_t>(solver, "column");
    c.solver.hierarchy_matrix.value = r.array<double>(solver, "value");
    c.solver.solves_on_hierarchy = r.attribute<std::int32_t>(solver, "solves_on_hierarchy");
    c.solver.fresh_iterations = r.attribute<std::int32_t>(solver, "fresh_iterations");
    if (!fits(c.solver.hierarchy_matrix, n)) r.refuse("its pressure solver's matrix does not fit its particles");
  }

  const hid_t run = r.group(file, "run");
  c.progress.for_each_value([&](const char* name, auto& value) {
    if (!assign(value, r.array<double>(run, name))) r.refuse(fmt::format("run value '{}' has the wrong size", name));
  });
  return c;
}

template void write_checkpoint(const std::filesystem::path&, const CaseOfRun&, const State<2>&, const SolverMemory*,
                               const RunProgress&, CheckpointShare);
template void write_checkpoint(const std::filesystem::path&, const CaseOfRun&, const State<3>&, const SolverMemory*,
                               const RunProgress&, CheckpointShare);
template Checkpoint<2> read_checkpoint<2>(const std::filesystem::path&, CheckpointShare);
template Checkpoint<3> read_checkpoint<3>(const std::filesystem::path&, CheckpointShare);

}  // namespace isph
