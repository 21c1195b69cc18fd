# bcnav_mcap: round trips for each compression, the reader on damaged recordings, and the
# writer's bytes against digests of a fixed recording (zlib to seal hand-made files; zstd and
# lz4 for their versions, which the compressed digests hold for).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BCNAV_MCAP_TEST_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(BCNAV_MCAP_TEST_LZ4 REQUIRED IMPORTED_TARGET liblz4)
bcnav_gtest(test_mcap LABEL unit
  SOURCES test_mcap_roundtrip.cpp test_mcap_damage.cpp test_mcap_golden.cpp
  LIBS bcnav_mcap ZLIB::ZLIB PkgConfig::BCNAV_MCAP_TEST_ZSTD PkgConfig::BCNAV_MCAP_TEST_LZ4)

# Chunk after chunk, the writer and the reader allocate no large block: buffers and contexts
# are reused. Replaces the C allocator's entry points: its own binary, not under sanitizers.
if(NOT BCNAV_SANITIZE)
  bcnav_gtest(test_mcap_alloc LABEL alloc
    SOURCES test_mcap_alloc.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_counter.cpp
    LIBS bcnav_mcap)
endif()

# The embedded omgidl schema text of the wire types.
bcnav_gtest(test_mcap_schema_text LABEL unit
  SOURCES test_schema_text.cpp
  LIBS bcnav_wire)

# The independent JavaScript check (tests/js/check_mcap.mjs) of recordings of the real wire
# types. Skips itself, visibly, without node or tests/js/node_modules.
find_program(BCNAV_NODE NAMES node nodejs)
bcnav_gtest(test_mcap_js_check LABEL unit TIMEOUT 180
  SOURCES test_mcap_js_check.cpp
  LIBS bcnav_mcap bcnav_wire)
target_compile_definitions(test_mcap_js_check PRIVATE
  BCNAV_NODE="${BCNAV_NODE}" BCNAV_JS_DIR="${CMAKE_SOURCE_DIR}/tests/js")
