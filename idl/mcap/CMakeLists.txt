# bcnav_mcap: MCAP recordings (https://mcap.dev/spec), written for this project from the
# specification. Depends on zstd, lz4 (frame format) and zlib (CRC32) only - not on Fast DDS,
# so the HAL replay board can link it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BCNAV_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(BCNAV_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)

# The sources, also compiled straight into the libFuzzer binary by tests/fuzz.
set(BCNAV_MCAP_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/records.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/compression.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reader.cpp
  CACHE INTERNAL "bcnav_mcap sources")

add_library(bcnav_mcap STATIC ${BCNAV_MCAP_SOURCES})
# Consumers include "mcap/mcap.hpp".
target_link_libraries(bcnav_mcap PRIVATE PkgConfig::BCNAV_ZSTD PkgConfig::BCNAV_LZ4 ZLIB::ZLIB)
set_target_properties(bcnav_mcap PROPERTIES POSITION_INDEPENDENT_CODE ON)
bcnav_project_target(bcnav_mcap)
