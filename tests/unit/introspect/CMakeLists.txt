# bcnav_introspect without a network: IDL text of every bcnav type, the DynamicData printers on
# samples serialized by the generated PubSubTypes, and the QoS mismatch rules. tools/ (and so
# bcnav_introspect) is not built with BCNAV_SANITIZE.
if(TARGET bcnav_introspect)
  bcnav_gtest(test_introspect LABEL unit
    SOURCES test_introspect.cpp
    LIBS bcnav_introspect)
endif()
