# The DDS node around the simulation: topics, clock modes, the bcnav-sim binary.

# Lockstep command bookkeeping: pure logic, no DDS (unit-tested alone).
add_library(bcnav_sim_commands STATIC command_tracker.cpp)
bcnav_project_target(bcnav_sim_commands)

# Fault injection (dropped and delayed samples): pure logic, no DDS (unit-tested alone).
add_library(bcnav_sim_faults STATIC fault_injection.cpp)
bcnav_project_target(bcnav_sim_faults)

add_library(bcnav_sim_node STATIC sim_node.cpp)
target_link_libraries(bcnav_sim_node PUBLIC bcnav_sim bcnav_sim_commands bcnav_sim_faults PRIVATE bcnav_wire Threads::Threads)
bcnav_project_target(bcnav_sim_node)

add_executable(bcnav-sim main.cpp)
target_link_libraries(bcnav-sim PRIVATE bcnav_sim_node bcnav_hal CLI11::CLI11)
bcnav_project_target(bcnav-sim)
