# bcnav_mcap: round trips for each compression, and the reader on damaged recordings.
bcnav_gtest(test_mcap LABEL unit
  SOURCES mcap_roundtrip_test.cpp mcap_damage_test.cpp
  LIBS bcnav_mcap)

# The embedded omgidl schema text of the wire types.
bcnav_gtest(test_mcap_schema_text LABEL unit
  SOURCES schema_text_test.cpp
  LIBS bcnav_wire)

# The independent JavaScript check (tests/js/check_mcap.mjs) of recordings of the real wire
# types. Skips itself, visibly, without node or tests/js/node_modules.
find_program(BCNAV_NODE NAMES node nodejs)
bcnav_gtest(test_mcap_js_check LABEL unit TIMEOUT 180
  SOURCES mcap_js_check_test.cpp
  LIBS bcnav_mcap bcnav_wire)
target_compile_definitions(test_mcap_js_check PRIVATE
  BCNAV_NODE="${BCNAV_NODE}" BCNAV_JS_DIR="${CMAKE_SOURCE_DIR}/tests/js")
