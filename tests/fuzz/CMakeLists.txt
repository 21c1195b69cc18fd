# Fuzz label: seeded mutation fuzzing that runs briefly in the suite; raise
# BCNAV_FUZZ_ITERATIONS to run longer.
# Every damaged world that still loads is also sensed: laser scans and camera frames
# (world_sense.cpp, shared with world_libfuzzer below).
bcnav_gtest(test_world_loader_fuzz LABEL fuzz TIMEOUT 300
  SOURCES test_world_loader_fuzz.cpp world_sense.cpp
  LIBS bcnav_sim_sensors)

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

# (b) mcap_reader_libfuzzer: coverage-guided libFuzzer (below), seeded by the recordings
# mcap_fuzz_seeds writes.
add_executable(mcap_fuzz_seeds mcap_fuzz_seeds_main.cpp)
target_link_libraries(mcap_fuzz_seeds PRIVATE bcnav_mcap_fuzz_seeds)
bcnav_project_target(mcap_fuzz_seeds)

# The seed corpora of weights_libfuzzer and dds_samples_libfuzzer (tests/fuzz/corpus/) are
# committed; this program writes them again when a format changes:
#   build/bin/bcnav_fuzz_corpus_seeds tests/fuzz/corpus
add_executable(bcnav_fuzz_corpus_seeds fuzz_corpus_seeds.cpp)
target_link_libraries(bcnav_fuzz_corpus_seeds PRIVATE bcnav_nn bcnav_msgs)
bcnav_project_target(bcnav_fuzz_corpus_seeds)

# Four coverage-guided libFuzzer targets, each built by clang directly with its own ASan+UBSan
# and the sources it reaches compiled in (the project compiler may be gcc), and each with a
# brief ctest (label fuzz) of a fixed seed and a bounded number of inputs, so the test command
# is the same every time (a CI run once failed on a find of its random seed):
#   mcap_reader_libfuzzer  bytes -> the MCAP reader (bcnav_mcap); seeds written by mcap_fuzz_seeds
#   world_libfuzzer        YAML text -> world loader -> laser scans and camera frames
#   weights_libfuzzer      bytes -> the weights files of both networks (firmware_like/nn)
#   dds_samples_libfuzzer  CDR bytes -> each bcnav_msgs type -> to_hal -> InputMonitor, ...
# The last three start from a committed seed corpus in tests/fuzz/corpus/<name>/
# (world_libfuzzer also from the built-in worlds). New inputs a run finds stay in
# build/tests/fuzz/<name>_corpus, a crash's input in build/tests/fuzz/<name>_artifacts/
# (replay: build/bin/<name>_libfuzzer <file>). To fuzz one for longer, e.g. an hour on both
# cores:
#   build/bin/mcap_fuzz_seeds build/tests/fuzz/mcap_reader_corpus
#   build/bin/mcap_reader_libfuzzer -max_total_time=3600 -jobs=2 -workers=2 \
#       build/tests/fuzz/mcap_reader_corpus
#   build/bin/world_libfuzzer -max_total_time=3600 -jobs=2 -workers=2 -timeout=60 \
#       build/tests/fuzz/world_corpus tests/fuzz/corpus/world sim_backend/worlds
#   build/bin/weights_libfuzzer -max_total_time=3600 build/tests/fuzz/weights_corpus \
#       tests/fuzz/corpus/weights
#   build/bin/dds_samples_libfuzzer -max_total_time=3600 -max_len=200000 \
#       build/tests/fuzz/dds_samples_corpus tests/fuzz/corpus/dds_samples
# A crash becomes a regression test: its input goes into the committed corpus (replayed by
# every brief run) and, for worlds, into tests/unit/world/test_world_bounds.cpp.
# The libFuzzer binaries carry their own sanitizers and run under the fuzz label, which the
# sanitizer builds do not run: they are built in the plain build only.
set(bcnav_libfuzzers mcap_reader world weights dds_samples)
find_program(BCNAV_CLANGXX NAMES clang++ clang++-14)

if(BCNAV_CLANGXX AND NOT BCNAV_SANITIZE)
  set(fuzz_flags -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
                 -fno-sanitize-recover=undefined)
  set(src ${CMAKE_SOURCE_DIR})

  # bin/<name>_libfuzzer from SOURCES (rebuilt when they or HEADERS or DEPENDS change), with
  # COMPILE (options before the sources) and LINK (libraries and objects after them).
  function(bcnav_libfuzzer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;COMPILE;LINK;DEPENDS" ${ARGN})
    set(out ${CMAKE_BINARY_DIR}/bin/${name}_libfuzzer)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${BCNAV_CLANGXX} -std=c++20 ${fuzz_flags} -I${src} ${ARG_COMPILE} ${ARG_SOURCES}
              ${ARG_LINK} -o ${out}
      DEPENDS ${ARG_SOURCES} ${ARG_HEADERS} ${ARG_DEPENDS}
      COMMENT "clang libFuzzer: ${name}_libfuzzer"
      VERBATIM)
    add_custom_target(${name}_libfuzzer ALL DEPENDS ${out})
  endfunction()

  # The brief ctest <name>_libfuzzer_brief: a fixed seed, libFuzzer's OPTIONS, the new-inputs
  # folder first and then the read-only CORPORA; FIXTURE: a test that must write seeds first.
  function(bcnav_libfuzzer_brief name)
    cmake_parse_arguments(ARG "" "TIMEOUT;FIXTURE" "OPTIONS;CORPORA" ${ARGN})
    set(dir ${CMAKE_CURRENT_BINARY_DIR})
    file(MAKE_DIRECTORY ${dir}/${name}_corpus ${dir}/${name}_artifacts)
    add_test(NAME ${name}_libfuzzer_brief
      COMMAND ${CMAKE_BINARY_DIR}/bin/${name}_libfuzzer -seed=1 ${ARG_OPTIONS}
              -print_final_stats=1 -artifact_prefix=${dir}/${name}_artifacts/
              ${dir}/${name}_corpus ${ARG_CORPORA})
    set_tests_properties(${name}_libfuzzer_brief PROPERTIES LABELS fuzz TIMEOUT ${ARG_TIMEOUT})
    if(ARG_FIXTURE)
      set_tests_properties(${name}_libfuzzer_brief PROPERTIES FIXTURES_REQUIRED ${ARG_FIXTURE})
    endif()
  endfunction()

  # mcap_reader_libfuzzer: bcnav_mcap and its compression libraries of the system.
  find_library(BCNAV_FUZZ_ZSTD zstd REQUIRED)
  find_library(BCNAV_FUZZ_LZ4 lz4 REQUIRED)
  find_library(BCNAV_FUZZ_Z z REQUIRED)
  file(GLOB mcap_headers ${src}/idl/mcap/*.hpp)
  bcnav_libfuzzer(mcap_reader
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader_fuzz.cpp ${BCNAV_MCAP_SOURCES}
    HEADERS ${mcap_headers}
    LINK ${BCNAV_FUZZ_ZSTD} ${BCNAV_FUZZ_LZ4} ${BCNAV_FUZZ_Z})
  add_test(NAME mcap_reader_libfuzzer_seeds
    COMMAND mcap_fuzz_seeds ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader_corpus)
  set_tests_properties(mcap_reader_libfuzzer_seeds PROPERTIES
    LABELS fuzz FIXTURES_SETUP mcap_libfuzzer_corpus)
  bcnav_libfuzzer_brief(mcap_reader OPTIONS -max_total_time=20 -timeout=10 TIMEOUT 120
    FIXTURE mcap_libfuzzer_corpus)

  # world_libfuzzer: the loader, the outline and the sensors; yaml-cpp and OpenCV of the system.
  find_library(BCNAV_FUZZ_YAML yaml-cpp REQUIRED)
  get_target_property(fuzz_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  file(GLOB world_fuzz_headers ${src}/sim_backend/world/*.hpp ${src}/sim_backend/sensors/*.hpp
       ${CMAKE_CURRENT_SOURCE_DIR}/world_sense.hpp)
  bcnav_libfuzzer(world
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/world_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/world_sense.cpp
      ${src}/sim_backend/world/world.cpp ${src}/sim_backend/world/texture.cpp
      ${src}/sim_backend/world/texture_sampling.cpp ${src}/sim_backend/world/world_loader.cpp
      ${src}/sim_backend/world/yaml_fields.cpp ${src}/sim_backend/world/outline.cpp
      ${src}/sim_backend/sensors/laser.cpp ${src}/sim_backend/sensors/camera.cpp
    HEADERS ${world_fuzz_headers}
    COMPILE -ffp-contract=off -isystem ${fuzz_eigen_inc} -isystem ${OpenCV_INCLUDE_DIRS}
      -DBCNAV_WORLDS_DIR="${src}/sim_backend/worlds"
    LINK ${BCNAV_FUZZ_YAML} -lopencv_imgcodecs -lopencv_imgproc -lopencv_core)
  # A world input costs far more than the others (procedural textures under ASan): about 3 per
  # second on a busy 2-core machine, so fewer runs and more time.
  bcnav_libfuzzer_brief(world OPTIONS -runs=300 -timeout=60 TIMEOUT 600
    CORPORA ${CMAKE_CURRENT_SOURCE_DIR}/corpus/world ${src}/sim_backend/worlds)

  # weights_libfuzzer: the two weights-file loaders.
  file(GLOB weights_fuzz_headers ${src}/firmware_like/nn/*.hpp
       ${src}/firmware_like/nn/convnet/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/weights_fuzz.hpp)
  bcnav_libfuzzer(weights
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/weights_fuzz.cpp ${src}/firmware_like/nn/weights_file.cpp
      ${src}/firmware_like/nn/convnet/convnet_weights.cpp
      ${src}/firmware_like/nn/convnet/convnet_arch.cpp
    HEADERS ${weights_fuzz_headers})
  bcnav_libfuzzer_brief(weights OPTIONS -runs=20000 -timeout=10 TIMEOUT 300
    CORPORA ${CMAKE_CURRENT_SOURCE_DIR}/corpus/weights)

  # dds_samples_libfuzzer: the generated types of this build folder (compiled as C++17: Fast
  # CDR 1.0's Cdr.h is ambiguous to clang in C++20), convert.cpp, the input monitor and the
  # simulation's command tracker; Fast DDS and Fast CDR of the system.
  find_library(BCNAV_FUZZ_FASTRTPS fastrtps REQUIRED)
  find_library(BCNAV_FUZZ_FASTCDR fastcdr REQUIRED)
  set(gen ${CMAKE_BINARY_DIR}/idl/gen)
  set(dds_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/dds_fuzz_gen)
  file(GLOB idl_files ${src}/idl/*.idl)
  set(dds_gen_sources)
  set(dds_gen_objects)
  foreach(idl ${idl_files})
    get_filename_component(stem ${idl} NAME_WE)
    foreach(suffix "" PubSubTypes TypeObject)
      list(APPEND dds_gen_sources ${gen}/bcnav_msgs/${stem}${suffix}.cxx)
      list(APPEND dds_gen_objects ${dds_gen_dir}/${stem}${suffix}.o)
    endforeach()
  endforeach()
  add_custom_command(
    OUTPUT ${dds_gen_objects}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dds_gen_dir}
    COMMAND ${BCNAV_CLANGXX} -std=c++17 ${fuzz_flags} -w -c -isystem ${gen}/bcnav_msgs
            ${dds_gen_sources}
    WORKING_DIRECTORY ${dds_gen_dir}
    DEPENDS bcnav_msgs ${dds_gen_sources}
    COMMENT "clang libFuzzer: the generated bcnav_msgs types"
    VERBATIM)
  file(GLOB dds_fuzz_headers ${src}/hal/*.hpp ${src}/hal/dds/convert.hpp
       ${src}/firmware_like/control/*.hpp ${src}/sim_backend/node/command_tracker.hpp
       ${src}/idl/wire/guarded_type.hpp)
  bcnav_libfuzzer(dds_samples
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dds_samples_fuzz.cpp ${src}/hal/dds/convert.cpp
      ${src}/firmware_like/control/input_monitor.cpp ${src}/sim_backend/node/command_tracker.cpp
    HEADERS ${dds_fuzz_headers}
    COMPILE -isystem ${gen}
    LINK ${dds_gen_objects} ${BCNAV_FUZZ_FASTRTPS} ${BCNAV_FUZZ_FASTCDR}
    DEPENDS ${dds_gen_objects})
  bcnav_libfuzzer_brief(dds_samples OPTIONS -runs=20000 -timeout=10 -max_len=200000 TIMEOUT 300
    CORPORA ${CMAKE_CURRENT_SOURCE_DIR}/corpus/dds_samples)
elseif(NOT BCNAV_SANITIZE)
  # Visible in the test results rather than silently absent.
  foreach(name ${bcnav_libfuzzers})
    add_test(NAME ${name}_libfuzzer_brief
      COMMAND sh -c "echo 'clang++ not found: ${name}_libfuzzer not built (tools/setup.sh installs clang)'; exit 77")
    set_tests_properties(${name}_libfuzzer_brief PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
  endforeach()
endif()
