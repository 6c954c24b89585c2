find_package(GTest REQUIRED)
include(GoogleTest)

# tests/unit/test_*.cpp: fast unit and physics tests (label "unit", also run under the sanitizers).
# tests/runs/test_*.cpp: whole runs of the solver and of the isph command (label "run").
function(isph_test_dir dir label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE isph_core GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE ISPH_BINARY="$<TARGET_FILE:isph>")
    add_dependencies(${name} isph)
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 120)
  endforeach()
endfunction()

isph_test_dir(unit unit)
isph_test_dir(runs run)

# tests/mpi/test_*.cpp: the distribution layer on 2 and 3 MPI ranks (label "mpi"), each file its own main
# (MPI_Init, GoogleTest, MPI_Finalize); built where isph has the distribution (MPI, hypre and Zoltan found).
if(ISPH_DISTRIBUTION)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_*.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE isph_core GTest::gtest)
    foreach(ranks 2 3)
      add_test(NAME ${name}.np${ranks}
               COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
                       $<TARGET_FILE:${name}> ${MPIEXEC_POSTFLAGS})
      # One thread a rank; Open MPI refuses root (containers, CI) without the two variables.
      set_tests_properties(${name}.np${ranks} PROPERTIES LABELS mpi PROCESSORS ${ranks} TIMEOUT 300
                           ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
    endforeach()
  endforeach()
  # isph run under mpiexec as a user starts it: the answer, the outputs, a failure and a killed rank.
  add_test(NAME RunOnRanks.np2
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/run_on_ranks.py --isph $<TARGET_FILE:isph>
                   --mpiexec ${MPIEXEC_EXECUTABLE} --source ${CMAKE_SOURCE_DIR})
  set_tests_properties(RunOnRanks.np2 PROPERTIES LABELS mpi PROCESSORS 2 TIMEOUT 300)
endif()

# The verification tooling (tools/verify.py, `make verify`) on synthetic output: its VTU reader, the exact
# solutions, each check passing exact data and failing perturbed data. Needs Debian's python3-numpy and
# python3-matplotlib, which tools/install-deps.sh installs.
if(EXISTS /usr/bin/python3)
  add_test(NAME VerifyTooling.SelfTest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/verify.py selftest)
  set_tests_properties(VerifyTooling.SelfTest PROPERTIES LABELS run)
  # The DKT event measures (tools/plot_dkt.py: kissing, the kiss's restitution, overtaking) on a synthetic
  # head-on collision of known restitution.
  add_test(NAME DktTooling.SelfTest COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/plot_dkt.py selftest)
  set_tests_properties(DktTooling.SelfTest PROPERTIES LABELS run)
endif()
