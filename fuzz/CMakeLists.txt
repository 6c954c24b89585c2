# Fuzz targets, one line each below: isph_fuzz_target(NAME) takes fuzz/NAME.cpp (LLVMFuzzerTestOneInput) and
# its seed corpus fuzz/corpus/NAME/, and builds
# - with ISPH_FUZZ (the fuzz preset, clang): the libFuzzer binary NAME, which `make fuzz` (fuzz/run.sh) runs;
# - with ISPH_BUILD_TESTS (every other preset): test_NAME, the seed corpus replayed through the same entry
#   point as one GoogleTest per file (label "unit", so the asan preset replays it too).
if(ISPH_FUZZ)
  add_custom_target(isph_fuzzers)
  set(ISPH_FUZZ_LIST ${CMAKE_CURRENT_BINARY_DIR}/targets.txt)
  file(WRITE ${ISPH_FUZZ_LIST} "")  # the names, one a line, for fuzz/run.sh
endif()
if(ISPH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

function(isph_fuzz_target name)
  if(ISPH_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE isph_core)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(isph_fuzzers ${name})
    file(APPEND ${ISPH_FUZZ_LIST} "${name}\n")
  endif()
  if(ISPH_BUILD_TESTS)
    add_executable(test_${name} ${name}.cpp corpus_replay.cpp)
    target_link_libraries(test_${name} PRIVATE isph_core GTest::gtest_main)
    target_compile_definitions(test_${name} PRIVATE ISPH_FUZZ_TARGET=${name}
                                                    ISPH_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
    # Listed when ctest runs, so that a file added to the corpus is a test without a rebuild.
    gtest_discover_tests(test_${name} DISCOVERY_MODE PRE_TEST NO_PRETTY_VALUES
                         PROPERTIES LABELS unit TIMEOUT 60)
  endif()
endfunction()

isph_fuzz_target(fuzz_case_file)
isph_fuzz_target(fuzz_expression)
isph_fuzz_target(fuzz_checkpoint)
