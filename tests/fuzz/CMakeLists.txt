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
# The libFuzzer binaries carry their own ASan+UBSan and run under the fuzz label, which the
# sanitizer builds do not run: they are built in the plain build only.
if(BCNAV_CLANGXX AND NOT BCNAV_SANITIZE)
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
    COMMAND ${mcap_fuzzer} -seed=1 -max_total_time=20 -timeout=10 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/mcap_fuzz_artifacts/ ${mcap_corpus})
  set_tests_properties(mcap_reader_libfuzzer_brief PROPERTIES
    LABELS fuzz TIMEOUT 120 FIXTURES_REQUIRED mcap_libfuzzer_corpus)
endif()

# The seed corpora of weights_libfuzzer and dds_samples_libfuzzer (tests/fuzz/corpus/) are
# committed; this program writes them again when a format changes:
#   build/bin/bcnav_fuzz_corpus_seeds tests/fuzz/corpus
add_executable(bcnav_fuzz_corpus_seeds fuzz_corpus_seeds.cpp)
target_link_libraries(bcnav_fuzz_corpus_seeds PRIVATE bcnav_nn bcnav_msgs)
bcnav_project_target(bcnav_fuzz_corpus_seeds)

# Three more coverage-guided libFuzzer targets, built like mcap_reader_libfuzzer (clang
# directly, ASan + UBSan, the sources they reach compiled in), each with a committed seed
# corpus in tests/fuzz/corpus/<name>/ (world_libfuzzer also starts from the built-in worlds)
# and a brief ctest of a fixed number of runs (label fuzz) that starts from it; new inputs it finds stay in build/tests/fuzz/<name>_corpus, a crash's
# input in build/tests/fuzz/<name>_artifacts/ (replay: build/bin/<name>_libfuzzer <file>).
#   world_libfuzzer        YAML text -> world loader -> laser scans and camera frames
#   weights_libfuzzer      bytes -> the weights files of both networks (firmware_like/nn)
#   dds_samples_libfuzzer  CDR bytes -> each bcnav_msgs type -> to_hal -> InputMonitor, ...
# To fuzz one for longer, e.g. an hour on both cores:
#   build/bin/world_libfuzzer -max_total_time=3600 -jobs=2 -workers=2 -timeout=60 \
#       build/tests/fuzz/world_corpus tests/fuzz/corpus/world sim_backend/worlds
#   build/bin/weights_libfuzzer -max_total_time=3600 build/tests/fuzz/weights_corpus \
#       tests/fuzz/corpus/weights
#   build/bin/dds_samples_libfuzzer -max_total_time=3600 -max_len=200000 \
#       build/tests/fuzz/dds_samples_corpus tests/fuzz/corpus/dds_samples
# A crash becomes a regression test: its input goes into the committed corpus (replayed by
# every brief run) and, for worlds, into tests/unit/world/test_world_bounds.cpp.
if(BCNAV_CLANGXX AND NOT BCNAV_SANITIZE)
  set(fuzz_flags -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
                 -fno-sanitize-recover=undefined)
  set(src ${CMAKE_SOURCE_DIR})
  set(bin ${CMAKE_BINARY_DIR}/bin)

  # world_libfuzzer: the loader, the outline and the sensors; yaml-cpp and OpenCV of the system.
  find_library(BCNAV_FUZZ_YAML yaml-cpp REQUIRED)
  get_target_property(fuzz_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(world_fuzz_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/world_fuzz.cpp ${CMAKE_CURRENT_SOURCE_DIR}/world_sense.cpp
    ${src}/sim_backend/world/world.cpp ${src}/sim_backend/world/texture.cpp
    ${src}/sim_backend/world/texture_sampling.cpp ${src}/sim_backend/world/world_loader.cpp
    ${src}/sim_backend/world/yaml_fields.cpp ${src}/sim_backend/world/outline.cpp
    ${src}/sim_backend/sensors/laser.cpp ${src}/sim_backend/sensors/camera.cpp)
  file(GLOB world_fuzz_headers ${src}/sim_backend/world/*.hpp ${src}/sim_backend/sensors/*.hpp
       ${CMAKE_CURRENT_SOURCE_DIR}/world_sense.hpp)
  set(world_fuzzer ${bin}/world_libfuzzer)
  add_custom_command(
    OUTPUT ${world_fuzzer}
    COMMAND ${BCNAV_CLANGXX} -std=c++20 ${fuzz_flags} -ffp-contract=off -I${src}
            -isystem ${fuzz_eigen_inc} -isystem ${OpenCV_INCLUDE_DIRS}
            -DBCNAV_WORLDS_DIR="${src}/sim_backend/worlds" ${world_fuzz_sources}
            ${BCNAV_FUZZ_YAML} -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
            -o ${world_fuzzer}
    DEPENDS ${world_fuzz_sources} ${world_fuzz_headers}
    COMMENT "clang libFuzzer: world_libfuzzer"
    VERBATIM)
  add_custom_target(world_libfuzzer ALL DEPENDS ${world_fuzzer})

  # weights_libfuzzer: the two weights-file loaders.
  set(weights_fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/weights_fuzz.cpp
    ${src}/firmware_like/nn/weights_file.cpp ${src}/firmware_like/nn/convnet/convnet_weights.cpp
    ${src}/firmware_like/nn/convnet/convnet_arch.cpp)
  file(GLOB weights_fuzz_headers ${src}/firmware_like/nn/*.hpp
       ${src}/firmware_like/nn/convnet/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/weights_fuzz.hpp)
  set(weights_fuzzer ${bin}/weights_libfuzzer)
  add_custom_command(
    OUTPUT ${weights_fuzzer}
    COMMAND ${BCNAV_CLANGXX} -std=c++20 ${fuzz_flags} -I${src} ${weights_fuzz_sources}
            -o ${weights_fuzzer}
    DEPENDS ${weights_fuzz_sources} ${weights_fuzz_headers}
    COMMENT "clang libFuzzer: weights_libfuzzer"
    VERBATIM)
  add_custom_target(weights_libfuzzer ALL DEPENDS ${weights_fuzzer})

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
  set(dds_fuzz_sources ${CMAKE_CURRENT_SOURCE_DIR}/dds_samples_fuzz.cpp
    ${src}/hal/dds/convert.cpp ${src}/firmware_like/control/input_monitor.cpp
    ${src}/sim_backend/node/command_tracker.cpp)
  file(GLOB dds_fuzz_headers ${src}/hal/*.hpp ${src}/hal/dds/convert.hpp
       ${src}/firmware_like/control/*.hpp ${src}/sim_backend/node/command_tracker.hpp
       ${src}/idl/wire/guarded_type.hpp)
  set(dds_fuzzer ${bin}/dds_samples_libfuzzer)
  add_custom_command(
    OUTPUT ${dds_fuzzer}
    COMMAND ${BCNAV_CLANGXX} -std=c++20 ${fuzz_flags} -I${src} -isystem ${gen} ${dds_fuzz_sources}
            ${dds_gen_objects} ${BCNAV_FUZZ_FASTRTPS} ${BCNAV_FUZZ_FASTCDR} -o ${dds_fuzzer}
    DEPENDS ${dds_fuzz_sources} ${dds_fuzz_headers} ${dds_gen_objects}
    COMMENT "clang libFuzzer: dds_samples_libfuzzer"
    VERBATIM)
  add_custom_target(dds_samples_libfuzzer ALL DEPENDS ${dds_fuzzer})

  # The brief runs: a fixed number of inputs from the committed seeds, with a fixed seed, so
  # the test command is the same every time (a CI run once failed on a find of its random
  # seed). New inputs come from the long runs above; each find joins the corpus.
  foreach(name world weights dds_samples)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus
                        ${CMAKE_CURRENT_BINARY_DIR}/${name}_artifacts)
  endforeach()
  add_test(NAME world_libfuzzer_brief
    COMMAND ${world_fuzzer} -seed=1 -runs=300 -timeout=60 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/world_artifacts/
            ${CMAKE_CURRENT_BINARY_DIR}/world_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/world
            ${src}/sim_backend/worlds)
  add_test(NAME weights_libfuzzer_brief
    COMMAND ${weights_fuzzer} -seed=1 -runs=20000 -timeout=10 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/weights_artifacts/
            ${CMAKE_CURRENT_BINARY_DIR}/weights_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/weights)
  add_test(NAME dds_samples_libfuzzer_brief
    COMMAND ${dds_fuzzer} -seed=1 -runs=20000 -timeout=10 -max_len=200000 -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/dds_samples_artifacts/
            ${CMAKE_CURRENT_BINARY_DIR}/dds_samples_corpus
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/dds_samples)
  set_tests_properties(world_libfuzzer_brief weights_libfuzzer_brief dds_samples_libfuzzer_brief
    PROPERTIES LABELS fuzz TIMEOUT 300)
  # A world input costs far more than the others (procedural textures under ASan): about 3 per
  # second on a busy 2-core machine, so fewer runs and more time.
  set_tests_properties(world_libfuzzer_brief PROPERTIES TIMEOUT 600)
elseif(NOT BCNAV_SANITIZE)
  # Visible in the test results rather than silently absent.
  foreach(name world weights dds_samples)
    add_test(NAME ${name}_libfuzzer_brief
      COMMAND sh -c "echo 'clang++ not found: ${name}_libfuzzer not built (tools/setup.sh installs clang)'; exit 77")
    set_tests_properties(${name}_libfuzzer_brief PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
  endforeach()
  add_test(NAME mcap_reader_libfuzzer_brief
    COMMAND sh -c "echo 'clang++ not found: mcap_reader_libfuzzer not built (tools/setup.sh installs clang)'; exit 77")
  set_tests_properties(mcap_reader_libfuzzer_brief PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77)
endif()
