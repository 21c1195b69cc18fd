# A lockstep peer of bcnav-sim (library, used by tests and benchmarks) and bcnav-drive-script.
add_library(bcnav_lockstep_peer STATIC lockstep_peer.cpp)
# The answer-repeat rule is the DDS board's (hal/dds/answer_repeat.hpp): bcnav_lockstep_rules.
target_link_libraries(bcnav_lockstep_peer PUBLIC bcnav_msgs bcnav_lockstep_rules
                      PRIVATE bcnav_wire)
bcnav_project_target(bcnav_lockstep_peer)

add_executable(bcnav-drive-script main.cpp)
target_link_libraries(bcnav-drive-script PRIVATE bcnav_lockstep_peer bcnav_hal CLI11::CLI11
                      opencv_core opencv_imgproc opencv_imgcodecs)
bcnav_project_target(bcnav-drive-script)
