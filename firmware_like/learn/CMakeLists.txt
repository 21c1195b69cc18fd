# bcnav_learn: what the online learner trains from - the replay buffer (in memory and on disk)
# and the data augmentation. Standard library and bcnav_nn only: nn/rng.hpp for randomness,
# nn/weights_file.hpp's CRC-32 for the buffer's file.
add_library(bcnav_learn STATIC augment.cpp replay_buffer.cpp)
target_link_libraries(bcnav_learn PUBLIC bcnav_nn)
bcnav_project_target(bcnav_learn)
# The augmentation's per-pixel loops are plain C++ meant to vectorise (as in bcnav_nn); no FMA
# contraction, so a seed gives the same bytes on processors with and without FMA.
set_source_files_properties(augment.cpp PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=off")
