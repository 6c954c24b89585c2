cmake_minimum_required(VERSION 3.22)
project(isph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ISPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ISPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISPH_FUZZ "Build the libFuzzer targets of fuzz/ (clang; the fuzz preset), everything under ASan and UBSan"
       OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(muparser REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)                            # their CRC-32

add_compile_options(-Wall -Wextra -Wpedantic)
# isph neither reads errno after a math function nor traps on floating-point exceptions: without both, sqrt
# is one instruction and comparisons may be made without branches, which lets loops such as the neighbour
# build's kernel loop be vectorised. Neither flag changes a value (unlike the rest of -ffast-math).
add_compile_options(-fno-math-errno -fno-trapping-math)
if(ISPH_SANITIZE OR ISPH_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ISPH_FUZZ)
  # Coverage for libFuzzer in all code, and undefined behaviour as a crash the fuzzer sees.
  add_compile_options(-fsanitize=fuzzer-no-link -fno-sanitize-recover=all)
endif()

file(GLOB_RECURSE ISPH_SOURCES CONFIGURE_DEPENDS src/isph/*.cpp)
# The particles over MPI ranks need MPI and Zoltan: their own library below, so that isph_core builds without.
list(FILTER ISPH_SOURCES EXCLUDE REGEX "/src/isph/distribution/")
add_library(isph_core STATIC ${ISPH_SOURCES})
target_include_directories(isph_core PUBLIC src)
target_link_libraries(isph_core PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX
                                        PRIVATE muparser::muparser ZLIB::ZLIB)
target_compile_definitions(isph_core PUBLIC ISPH_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/plot_run.py"
                                             ISPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# hypre (BoomerAMG) for the scalable pressure solve; optional, Debian's build comes with MPI.
find_package(MPI COMPONENTS CXX)
find_library(HYPRE_LIBRARY NAMES HYPRE)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
if(HYPRE_LIBRARY AND HYPRE_INCLUDE_DIR AND MPI_CXX_FOUND)
  message(STATUS "isph: hypre found: ${HYPRE_LIBRARY}")
  target_include_directories(isph_core SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(isph_core PRIVATE ${HYPRE_LIBRARY} MPI::MPI_CXX)
  target_compile_definitions(isph_core PUBLIC ISPH_HAVE_HYPRE)
else()
  message(STATUS "isph: hypre not found; numerics.ppe_solver = \"bicgstab-amg\" is unavailable")
endif()

# The particles over MPI ranks (issue 26): Zoltan's partitions, migration and halos, the pressure rows
# numbered over the ranks, and the exchange a distributed Simulation steps with (src/isph/distribution/),
# so that `mpirun -np N isph run CASE` runs on N ranks. Part of isph_core where MPI, hypre and Debian's
# Zoltan (libtrilinos-zoltan-dev) are found (ISPH_HAVE_DISTRIBUTION); not in the fuzz build.
find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos)
find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan)
set(ISPH_DISTRIBUTION OFF)
if(MPI_CXX_FOUND AND ZOLTAN_INCLUDE_DIR AND ZOLTAN_LIBRARY AND HYPRE_LIBRARY AND HYPRE_INCLUDE_DIR
   AND NOT ISPH_FUZZ)
  message(STATUS "isph: Zoltan found: ${ZOLTAN_LIBRARY}")
  set(ISPH_DISTRIBUTION ON)
  file(GLOB ISPH_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS src/isph/distribution/*.cpp)
  target_sources(isph_core PRIVATE ${ISPH_DISTRIBUTED_SOURCES})
  target_include_directories(isph_core SYSTEM PRIVATE ${ZOLTAN_INCLUDE_DIR} PUBLIC ${HYPRE_INCLUDE_DIR})
  target_link_libraries(isph_core PUBLIC MPI::MPI_CXX ${HYPRE_LIBRARY} PRIVATE ${ZOLTAN_LIBRARY})
  target_compile_definitions(isph_core PUBLIC ISPH_HAVE_DISTRIBUTION)
else()
  message(STATUS "isph: MPI, hypre or Zoltan not found; isph runs on one process only")
endif()

# Checkpoints (src/isph/restart/) in HDF5: with the distribution Debian's MPI build (libhdf5-openmpi-dev), by
# which all ranks write one file (HDF5's MPI-IO driver); without it the serial build. Each is named: hdf5.pc
# is an alternative that points to the MPI build where both are installed.
# (Their prefixes differ, so that a build folder that changes from one to the other finds the other's library.)
if(ISPH_DISTRIBUTION)
  pkg_check_modules(HDF5_MPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
  target_link_libraries(isph_core PRIVATE PkgConfig::HDF5_MPI)
else()
  pkg_check_modules(HDF5_SERIAL REQUIRED IMPORTED_TARGET hdf5-serial)
  target_link_libraries(isph_core PRIVATE PkgConfig::HDF5_SERIAL)
endif()

add_executable(isph src/app/main.cpp)
target_link_libraries(isph PRIVATE isph_core CLI11::CLI11)
set_target_properties(isph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(isph_bench bench/bench_phases.cpp)
  target_link_libraries(isph_bench PRIVATE isph_core benchmark::benchmark)
  set_target_properties(isph_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  add_executable(isph_bench_bodies bench/bench_bodies.cpp)
  target_link_libraries(isph_bench_bodies PRIVATE isph_core benchmark::benchmark)
  set_target_properties(isph_bench_bodies PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
# The size and the write and read times of a checkpoint (docs/performance.md).
add_executable(isph_bench_checkpoint bench/bench_checkpoint.cpp)
target_link_libraries(isph_bench_checkpoint PRIVATE isph_core)
set_target_properties(isph_bench_checkpoint PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The whole step in 3D at n^3 particles, one size per process (docs/performance.md).
add_executable(isph_bench_3d bench/bench_three_dimensions.cpp)
target_link_libraries(isph_bench_3d PRIVATE isph_core)
set_target_properties(isph_bench_3d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# hypre's own solve on one or two MPI ranks (tools/bench.py runs it under mpirun).
if(TARGET MPI::MPI_CXX AND HYPRE_LIBRARY AND HYPRE_INCLUDE_DIR)
  add_executable(isph_two_rank_solve bench/bench_two_rank_solve.cpp)
  target_include_directories(isph_two_rank_solve SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(isph_two_rank_solve PRIVATE isph_core ${HYPRE_LIBRARY} MPI::MPI_CXX)
  set_target_properties(isph_two_rank_solve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()

if(ISPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
