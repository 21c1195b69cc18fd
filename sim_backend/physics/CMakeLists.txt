# The Simbody robot. Simbody headers are included only by the .cpp files here.
add_library(bcnav_sim_physics STATIC robot.cpp)
target_link_libraries(bcnav_sim_physics PUBLIC bcnav_sim_world PRIVATE ${Simbody_LIBRARIES})
target_include_directories(bcnav_sim_physics SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
# Simbody 3.7's headers do not compile as C++20: its index types' operator== become ambiguous
# with the reversed candidates C++20 adds (simbody/simbody#710, fixed after 3.7). This library's
# only source is the one translation unit that includes them, and its public header
# (robot.hpp) is plain C++17, so it alone is built as C++17; everything else stays C++20.
set_target_properties(bcnav_sim_physics PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
# Debian builds libSimTK* without NDEBUG, and some of Simbody's inline classes change layout with
# NDEBUG (CacheEntryInfo in StateImpl.h keeps debug version records). An inline function compiled
# here with NDEBUG would be picked by the dynamic linker for the library's own calls too and
# corrupt its State (it crashed in realizeTopology). So this translation unit is always built
# without NDEBUG, matching the library.
target_compile_options(bcnav_sim_physics PRIVATE -UNDEBUG)
bcnav_project_target(bcnav_sim_physics)
