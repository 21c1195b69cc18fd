add_subdirectory(world)
add_subdirectory(drive_script)
add_subdirectory(nav_eval)
add_subdirectory(introspect)  # bcnav_introspect: discovery, raw samples, types over TypeLookup
add_subdirectory(topic)       # bcnav-topic
add_subdirectory(record)      # bcnav-record
add_subdirectory(replay)      # bcnav-replay
add_subdirectory(common)      # bcnav_process: child processes and DDS domains (experiment, tests)
add_subdirectory(analysis)    # bcnav_analysis: manifest, tracks, metrics, results
add_subdirectory(experiment)  # bcnav-experiment: the paper's protocol over processes
add_subdirectory(report)      # bcnav-report: figures and the HTML page
add_subdirectory(train)       # bcnav-train: offline training and scoring of the CNN on recordings
if(BCNAV_BENCHMARKS)
  add_subdirectory(bench)
endif()
