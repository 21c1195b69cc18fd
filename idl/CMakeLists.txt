# The wire: OMG IDL of every topic type, compiled by fastddsgen at build time into the
# bcnav_msgs library, plus bcnav_wire (topic table, QoS, participant set-up and the endpoints
# of each role) that every DDS process of the project shares. Nothing generated is committed.

set(BCNAV_IDL_FILES
  SampleHeader.idl
  LaserScan.idl
  CameraFrame.idl
  Pose2D.idl
  Contact.idl
  DriveCommand.idl
  SimTick.idl
  Activations.idl
  ControllerStatus.idl
)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/bcnav_msgs)
set(gen_sources)
set(idl_paths)
foreach(idl ${BCNAV_IDL_FILES})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl})
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND gen_sources ${gen_dir}/${stem}${suffix}.cxx)
    list(APPEND gen_headers ${gen_dir}/${stem}${suffix}.h)
  endforeach()
endforeach()

# One fastddsgen run for all files: it is a JVM start-up per call, and the types include each
# other. -typeobject emits the XTypes TypeObject so tools can discover types over TypeLookup.
add_custom_command(
  OUTPUT ${gen_sources} ${gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN} -typeobject -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${gen_dir} ${idl_paths}
          > ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen.log
  DEPENDS ${idl_paths}
  COMMENT "fastddsgen: generating bcnav_msgs from ${CMAKE_CURRENT_SOURCE_DIR}/*.idl"
  VERBATIM)

add_library(bcnav_msgs STATIC ${gen_sources})
# Generated code is not ours to keep warning-free; -w keeps the project's -Werror off it.
target_compile_options(bcnav_msgs PRIVATE -w)
target_include_directories(bcnav_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/gen)
target_link_libraries(bcnav_msgs PUBLIC fastrtps fastcdr)
set_target_properties(bcnav_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The self-contained OMG IDL text of each type (MCAP "omgidl" schemas), generated from the
# .idl files above at build time: wire/schema_text.cmake.
set(schema_text_inc ${CMAKE_CURRENT_BINARY_DIR}/gen/wire/schema_text.inc)
add_custom_command(
  OUTPUT ${schema_text_inc}
  COMMAND ${CMAKE_COMMAND} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR} "-DIDL_FILES=${BCNAV_IDL_FILES}"
          -DOUT=${schema_text_inc} -P ${CMAKE_CURRENT_SOURCE_DIR}/wire/schema_text.cmake
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/wire/schema_text.cmake
  COMMENT "schema_text: embedding the IDL text of the wire types"
  VERBATIM)

add_library(bcnav_wire STATIC wire/topics.cpp wire/participant.cpp wire/participant_id.cpp wire/endpoints.cpp
            wire/schema_text.cpp ${schema_text_inc})
target_include_directories(bcnav_wire PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/gen/wire)
target_link_libraries(bcnav_wire PUBLIC bcnav_msgs)
bcnav_project_target(bcnav_wire)

# The IDL text ships with the binaries: bcnav-topic info and bcnav-record embed it as schema.
install(FILES ${BCNAV_IDL_FILES} DESTINATION share/bcnav/idl)
add_subdirectory(mcap)  # bcnav_mcap: MCAP recordings of the wire
