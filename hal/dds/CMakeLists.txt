# bcnav_hal_convert: the wire <-> HAL conversions (convert.hpp). Their own library because two
# boards need them: the DDS board on its listener threads and the replay board on the samples
# of a recording. Depends on the generated types only, not on a participant.
add_library(bcnav_hal_convert STATIC convert.cpp)
target_link_libraries(bcnav_hal_convert PUBLIC bcnav_hal bcnav_msgs)
bcnav_project_target(bcnav_hal_convert)

# bcnav_lockstep_rules: the controller side's rules of the lockstep protocol, plain logic
# without DDS (unit-tested alone): when a tick may be released (tick_gate) and when an answer
# is written again (answer_repeat). Kept by the DDS board and by the lockstep test peer
# (tools/drive_script), so both follow the one rule.
add_library(bcnav_lockstep_rules STATIC tick_gate.cpp answer_repeat.cpp)
target_link_libraries(bcnav_lockstep_rules PUBLIC bcnav_hal)
bcnav_project_target(bcnav_lockstep_rules)

# bcnav_hal_dds: the controller's board over Fast DDS. Its public header names no DDS type, so
# bcnav_wire (and through it Fast DDS and the generated types) stays a private dependency.
add_library(bcnav_hal_dds STATIC dds_board.cpp)
target_link_libraries(bcnav_hal_dds PUBLIC bcnav_hal
                      PRIVATE bcnav_lockstep_rules bcnav_hal_convert bcnav_wire)
bcnav_project_target(bcnav_hal_dds)
