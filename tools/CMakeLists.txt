add_subdirectory(world)
add_subdirectory(drive_script)
add_subdirectory(nav_eval)
add_subdirectory(introspect)  # bcnav_introspect: discovery, raw samples, types over TypeLookup
add_subdirectory(topic)       # bcnav-topic
add_subdirectory(record)      # bcnav-record
add_subdirectory(replay)      # bcnav-replay
if(BCNAV_BENCHMARKS)
  add_subdirectory(bench)
endif()
