// IntrospectionParticipant: a DomainParticipant for tools that observe a domain (bcnav-topic,
// bcnav-record), with DDS-Security when given a secure folder. TypeLookup client and server on; its
// listener feeds a DomainGraph (discovery) and a TypeResolver (type information / type objects).
// Does not register bcnav's generated TypeObjects, so TypeLookup is really exercised; TypeResolver
// falls back to them if needed.
//
// Raw readers go on readers(), a second participant: a successful register_remote_type
// registers a DynamicPubSubType under the type name on get(), and a participant cannot hold
// two types of one name, so the raw type could not be registered next to it.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <string>

#include "tools/introspect/graph.hpp"
#include "tools/introspect/type_resolver.hpp"

namespace bcnav::tools::introspect {

class IntrospectionParticipant : private dds::DomainParticipantListener {
 public:
  // Throws std::runtime_error naming the domain when the participant cannot be created. With
  // `secure_dir`, both participants authenticate as `identity` of that folder (DDS-Security,
  // wire::apply_security: the same properties as every other bcnav participant); a missing or
  // unreadable file of it is a std::runtime_error naming the file.
  explicit IntrospectionParticipant(int domain, const std::string& name = "bcnav-introspect",
                                    const std::string& secure_dir = "",
                                    const std::string& identity = "inspector");
  ~IntrospectionParticipant() override;
  IntrospectionParticipant(const IntrospectionParticipant&) = delete;
  IntrospectionParticipant& operator=(const IntrospectionParticipant&) = delete;

  dds::DomainParticipant& get() { return *participant_; }
  // Where RawReaders belong (its endpoints are marked local in the graph too).
  dds::DomainParticipant& readers() { return *readers_; }
  DomainGraph& graph() { return graph_; }
  TypeResolver& types() { return types_; }
  int domain() const { return domain_; }

 private:
  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override;
  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override;
  void on_type_discovery(dds::DomainParticipant*, const rtps::SampleIdentity&,
                         const eprosima::fastrtps::string_255& topic,
                         const xtypes::TypeIdentifier* identifier, const xtypes::TypeObject* object,
                         xtypes::DynamicType_ptr dyn_type) override;
  void on_type_information_received(dds::DomainParticipant*,
                                    const eprosima::fastrtps::string_255 topic_name,
                                    const eprosima::fastrtps::string_255 type_name,
                                    const xtypes::TypeInformation& type_information) override;

  int domain_;
  DomainGraph graph_;
  TypeResolver types_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::DomainParticipant* readers_ = nullptr;
};

}  // namespace bcnav::tools::introspect
