# bcnav_analysis: what an experiment produced, read back and measured - the manifest, runs as
# tracks (from MCAP recordings and event logs), per-episode metrics, and results.json/.md.
# Used by bcnav-experiment (results at the end) and bcnav-report (figures).
add_library(bcnav_analysis STATIC
  manifest.cpp       # experiment.json
  track_loader.cpp   # MCAP + event log -> Track
  metrics.cpp        # per-episode metrics, floor grid and coverage
  blocked_ahead.cpp  # the driving policy's blocked-ahead test on targets vs predictions
  results.cpp        # aggregation, targets, claims
  results_json.cpp   # results.json: one writer and one reader
  results_tables.cpp # results.md and the terminal table
  )
# bcnav_sim_world is public: metrics.hpp takes a sim::World (world/world.hpp). bcnav_nav: the
# policies' config structs and front-cell selection, which the blocked-ahead test uses.
target_link_libraries(bcnav_analysis PUBLIC nlohmann_json::nlohmann_json bcnav_sim_world
                      PRIVATE bcnav_replay_core bcnav_nav)
bcnav_project_target(bcnav_analysis)
