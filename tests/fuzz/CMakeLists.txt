# Fuzz label: seeded mutation fuzzing that runs briefly in the suite; raise
# BCNAV_FUZZ_ITERATIONS to run longer.
bcnav_gtest(test_world_loader_fuzz LABEL fuzz TIMEOUT 300
  SOURCES test_world_loader_fuzz.cpp
  LIBS bcnav_sim_world)

# The weights-file loader: damaged files (bytes, header fields with a valid header checksum,
# payload values with a valid payload checksum, lengths) load or are refused with a
# WeightsError, and a refused file never changes the network.
bcnav_gtest(test_weights_file_fuzz LABEL fuzz TIMEOUT 300
  SOURCES test_weights_file_fuzz.cpp
  LIBS bcnav_nn)

# The MCAP reader (bcnav_mcap), two ways, through one entry point (mcap_reader_fuzz.cpp):
# (a) test_mcap_reader_fuzz: the project compiler, seeded mutations of Writer-made recordings.
add_library(bcnav_mcap_fuzz_seeds STATIC mcap_fuzz_seeds.cpp)
target_link_libraries(bcnav_mcap_fuzz_seeds PUBLIC bcnav_mcap)
bcnav_project_target(bcnav_mcap_fuzz_seeds)

bcnav_gtest(test_mcap_reader_fuzz LABEL fuzz TIMEOUT 300
  SOURCES test_mcap_reader_fuzz.cpp mcap_reader_fuzz.cpp
  LIBS bcnav_mcap_fuzz_seeds bcnav_mcap)

# (b) mcap_reader_libfuzzer: coverage-guided libFuzzer with ASan+UBSan, the bcnav_mcap sources
# compiled into it by clang directly (the project compiler may be gcc). The ctest
# mcap_reader_libfuzzer_brief runs it for 20 s on the seeds mcap_fuzz_seeds writes; new inputs
# it finds stay in build/tests/fuzz/mcap_corpus. To fuzz longer, e.g. an hour on both cores:
#   build/bin/mcap_fuzz_seeds build/tests/fuzz/mcap_corpus
#   build/bin/mcap_reader_libfuzzer -max_total_time=3600 -jobs=2 -workers=2 \
#       build/tests/fuzz/mcap_corpus
# A crash leaves its input in build/tests/fuzz/mcap_fuzz_artifacts/; replay it with
#   build/bin/mcap_reader_libfuzzer <that file>
add_executable(mcap_fuzz_seeds mcap_fuzz_seeds_main.cpp)
target_link_libraries(mcap_fuzz_seeds PRIVATE bcnav_mcap_fuzz_seeds)
bcnav_project_target(mcap_fuzz_seeds)

find_program(BCNAV_CLANGXX NAMES clang++ clang++-14)
if(BCNAV_CLANGXX)
  find_library(BCNAV_FUZZ_ZSTD zstd REQUIRED)
  find_library(BCNAV_FUZZ_LZ4 lz4 REQUIRED)
  find_library(BCNAV_FUZZ_Z z REQUIRED)
  set(mcap_fuzzer ${CMAKE_BINARY_DIR}/bin/mcap_reader_libfuzzer)
  file(GLOB mcap_headers ${CMAKE_SOURCE_DIR}/idl/mcap/*.hpp)
  add_custom_command(
    OUTPUT ${mcap_fuzzer}
    COMMAND ${BCNAV_CLANGXX} -std=c++20 -g -O1 -fno-omit-frame-pointer
            -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
            -I${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_fuzz.cpp
            ${BCNAV_MCAP_SOURCES} ${BCNAV_FUZZ_ZSTD} ${BCNAV_FUZZ_LZ4} ${BCNAV_FUZZ_Z}
            -o ${mcap_fuzzer}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_fuzz.cpp ${BCNAV_MCAP_SOURCES} ${mcap_headers}
    COMMENT "clang libFuzzer: mcap_reader_libfuzzer"
    VERBATIM)
  add_custom_target(mcap_reader_libfuzzer ALL DEPENDS ${mcap_fuzzer})

  set(mcap_corpus ${CMAKE_CURRENT_BINARY_DIR}/mcap_corpus)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/mcap_fuzz_artifacts)
  add_test(NAME mcap_reader_libfuzzer_seeds COMMAND mcap_fuzz_seeds ${mcap_corpus})
  set_tests_properties(mcap_reader_libfuzzer_seeds PROPERTIES
    LABELS fuzz FIXTURES_SETUP mcap_libfuzzer_corpus)
  add_test(NAME mcap_reader_libfuzzer_brief
    COMMAND ${mcap_fuzzer} -max_total_time=20 -timeout=10 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/mcap_fuzz_artifacts/ ${mcap_corpus})
  set_tests_properties(mcap_reader_libfuzzer_brief PROPERTIES
    LABELS fuzz TIMEOUT 120 FIXTURES_REQUIRED mcap_libfuzzer_corpus)
else()
  # Visible in the test results rather than silently absent.
  add_test(NAME mcap_reader_libfuzzer_brief
    COMMAND sh -c "echo 'clang++ not found: mcap_reader_libfuzzer not built (tools/setup.sh installs clang)'; exit 77")
  set_tests_properties(mcap_reader_libfuzzer_brief PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
endif()
