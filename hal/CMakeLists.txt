# The hardware abstraction layer. bcnav_hal is the interfaces and the hand-over drivers
# (header-only, standard library only): the controller core links it and nothing else of hal/.
# Each board is its own library, linked only by the binary that chooses it.
add_library(bcnav_hal INTERFACE)
target_link_libraries(bcnav_hal INTERFACE Threads::Threads)

add_subdirectory(dds)       # bcnav_hal_dds: Fast DDS readers and writers (bcnav-sim, a robot)
add_subdirectory(loopback)  # bcnav_hal_loopback: the simulation in the same process
add_subdirectory(replay)  # bcnav_hal_replay: a recording played back tick by tick
