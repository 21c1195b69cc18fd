# bcnav-experiment: the paper's protocol (training cycles in the training worlds, then test
# episodes in the test worlds, with the laser and blind baselines) over separate bcnav-sim,
# bcnav-controller and bcnav-record processes on a DDS domain of its own.
#
# bcnav_experiment_plan: the protocol as a pure list of runs (unit-tested). The children and
# the --domain auto claim are tools/common's (bcnav_process), shared with the tests.
add_library(bcnav_experiment_plan STATIC protocol.cpp)
target_link_libraries(bcnav_experiment_plan PUBLIC bcnav_analysis)
bcnav_project_target(bcnav_experiment_plan)

# bcnav_experiment_worlds: the generated training worlds (--generated-train-worlds), written
# before the plan is made.
add_library(bcnav_experiment_worlds STATIC generated_worlds.cpp)
target_link_libraries(bcnav_experiment_worlds PUBLIC bcnav_experiment_plan bcnav_sim_world)
bcnav_project_target(bcnav_experiment_worlds)

# bcnav_experiment_runner: one run's processes, started, watched and stopped (unit-tested with
# stand-in programs).
add_library(bcnav_experiment_runner STATIC
  monitor.cpp        # the experiment's DDS reader of clock, drive and status
  run_executor.cpp)  # one run: start order, supervision, stop, a start-up retry
target_link_libraries(bcnav_experiment_runner PUBLIC bcnav_experiment_plan bcnav_process
                      bcnav_wire bcnav_hal Threads::Threads)
bcnav_project_target(bcnav_experiment_runner)

add_executable(bcnav-experiment
  main.cpp          # options, the loop over runs, manifest, results, report
  config.cpp        # config.json: the options and command lines the manifest lacks
  scheduler.cpp     # the runs on --jobs side by side, dependencies first
  progress.cpp)     # the progress line
target_link_libraries(bcnav-experiment PRIVATE bcnav_experiment_runner bcnav_experiment_plan
                      bcnav_experiment_worlds bcnav_analysis bcnav_process bcnav_wire bcnav_hal
                      bcnav_sim_world bcnav_version opencv_core CLI11::CLI11 Threads::Threads)
target_compile_definitions(bcnav-experiment PRIVATE
                           BCNAV_SIMBODY_VERSION="${Simbody_VERSION}")
bcnav_project_target(bcnav-experiment)
