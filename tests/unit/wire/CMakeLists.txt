# The wire's rules that need no middleware running (idl/wire): the lockstep resend schedule,
# the participant id choice.
bcnav_gtest(test_wire_rules LABEL unit SOURCES test_lockstep_resend.cpp test_participant_id.cpp
            LIBS bcnav_wire)
