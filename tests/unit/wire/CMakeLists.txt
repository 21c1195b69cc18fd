# The wire's protocol rules that need no middleware (idl/wire).
bcnav_gtest(test_wire_rules LABEL unit SOURCES test_lockstep_resend.cpp)
