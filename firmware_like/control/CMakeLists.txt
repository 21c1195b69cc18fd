# The control loop's core: the fixed-rate scheduler, its timing statistics, the input monitor
# (the failsafe's eyes), real-time setup, and the learner and the controller. Standard library
# and POSIX only, over the hal/ interfaces. Add a source file by adding one line below.
set(BCNAV_CONTROL_SOURCES
  stage_stats.cpp
  rate_loop.cpp
  input_monitor.cpp
  realtime.cpp
)
add_library(bcnav_control STATIC ${BCNAV_CONTROL_SOURCES})
target_link_libraries(bcnav_control PUBLIC bcnav_hal)
bcnav_project_target(bcnav_control)

# The controller itself: the tick pipeline over a hal::Board, the learner and the event log.
# A library of its own above bcnav_control, since it pulls in the cells, the policies and the
# network.
add_library(bcnav_controller STATIC controller.cpp learner.cpp replay_trainer.cpp event_log.cpp)
target_link_libraries(bcnav_controller PUBLIC bcnav_control bcnav_cells bcnav_nav bcnav_nn bcnav_learn)
bcnav_project_target(bcnav_controller)
