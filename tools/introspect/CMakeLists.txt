# bcnav_introspect: observe a DDS domain without the generated types — discovery graph, raw
# subscriptions, XTypes type resolution over TypeLookup, IDL text and DynamicData printing.
# Used by bcnav-topic and bcnav-record.
add_library(bcnav_introspect STATIC
  graph.cpp          # DomainGraph: topics and endpoints from discovery
  qos_match.cpp      # why a reader and a writer do not match
  raw_type.cpp       # RawPubSubType: serialized bytes untouched
  raw_reader.cpp     # RawReader and the QoS matching discovered writers
  type_resolver.cpp  # TypeResolver: TypeLookup, discovery, generated TypeObjects
  participant.cpp    # IntrospectionParticipant: the listener wiring it together
  idl_writer.cpp     # to_idl: OMG IDL text of a DynamicType
  decoder.cpp        # CDR bytes to DynamicData
  printer.cpp        # DynamicData as text, one field, CSV
)
target_link_libraries(bcnav_introspect PUBLIC bcnav_wire fastrtps fastcdr)
bcnav_project_target(bcnav_introspect)
