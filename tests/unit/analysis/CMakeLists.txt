# analysis: tracks from MCAP + event logs, per-episode metrics (with the policies' blocked-ahead
# test, checked against bcnav_nav's policies), results of a synthetic experiment.
if(TARGET bcnav_analysis)
  bcnav_gtest(test_analysis LABEL unit
    SOURCES test_metrics.cpp test_track_loader.cpp test_results.cpp test_results_json.cpp
    LIBS bcnav_analysis bcnav_nav bcnav_mcap bcnav_replay_core bcnav_test_files)
endif()
