// IntrospectionParticipant (see participant.hpp).
#include "tools/introspect/participant.hpp"

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastrtps/types/DynamicType.h>

#include <cstdlib>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <iostream>
#include <stdexcept>

#include "idl/wire/participant.hpp"

namespace bcnav::tools::introspect {

namespace {
// BCNAV_INTROSPECT_TRACE=1 prints every type callback: how the TypeLookup paths of Fast DDS 2.9
// behave was found this way, and it is how to check them again after an upgrade.
bool trace() {
  static const bool on = std::getenv("BCNAV_INTROSPECT_TRACE") != nullptr;
  return on;
}
}  // namespace

IntrospectionParticipant::IntrospectionParticipant(int domain, const std::string& name,
                                                   const std::string& secure_dir,
                                                   const std::string& identity)
    : domain_(domain) {
  dds::DomainParticipantQos qos = wire::base_participant_qos(name);
  if (!secure_dir.empty()) wire::apply_security(qos, secure_dir, identity);
  qos.wire_protocol().builtin.typelookup_config.use_client = true;
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
  // Every discovery callback, type callbacks included, but no data callbacks: those belong to
  // the readers' own listeners.
  dds::StatusMask mask = dds::StatusMask::none();
  participant_ = wire::create_domain_participant(domain, qos, this, mask);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(domain));
  }
  graph_.add_local_prefix(participant_->guid().guidPrefix);
  dds::DomainParticipantQos rqos = wire::base_participant_qos(name + "-readers");
  if (!secure_dir.empty()) wire::apply_security(rqos, secure_dir, identity);
  readers_ = wire::create_domain_participant(domain, rqos);
  if (readers_ == nullptr) {
    wire::delete_domain_participant(participant_);
    throw std::runtime_error("cannot create DDS participant on domain " + std::to_string(domain));
  }
  graph_.add_local_prefix(readers_->guid().guidPrefix);
  types_.attach(participant_);
}

IntrospectionParticipant::~IntrospectionParticipant() {
  wire::delete_domain_participant(readers_);
  participant_->set_listener(nullptr);
  wire::delete_domain_participant(participant_);
}

void IntrospectionParticipant::on_participant_discovery(dds::DomainParticipant*,
                                                        rtps::ParticipantDiscoveryInfo&& info) {
  graph_.on_participant(info);
}

void IntrospectionParticipant::on_publisher_discovery(dds::DomainParticipant*,
                                                      rtps::WriterDiscoveryInfo&& info) {
  graph_.on_writer(info);
  const auto& d = info.info;
  if (trace()) {
    std::cerr << "[introspect] writer " << d.topicName() << " type " << d.typeName()
              << " type_information="
              << (d.has_type_information() && d.type_information().assigned())
              << " type_object=" << (d.has_type() && d.type().m_type_object._d() != 0) << '\n';
  }
  if (d.has_type_information() && d.type_information().assigned()) {
    types_.on_type_information(d.typeName().to_string(), d.type_information().type_information);
  }
}

void IntrospectionParticipant::on_subscriber_discovery(dds::DomainParticipant*,
                                                       rtps::ReaderDiscoveryInfo&& info) {
  graph_.on_reader(info);
  const auto& d = info.info;
  if (d.has_type_information() && d.type_information().assigned()) {
    types_.on_type_information(d.typeName().to_string(), d.type_information().type_information);
  }
}

void IntrospectionParticipant::on_type_discovery(dds::DomainParticipant*,
                                                 const rtps::SampleIdentity&,
                                                 const eprosima::fastrtps::string_255& topic,
                                                 const xtypes::TypeIdentifier*,
                                                 const xtypes::TypeObject* object,
                                                 xtypes::DynamicType_ptr dyn_type) {
  if (trace()) {
    std::cerr << "[introspect] on_type_discovery topic " << topic << " dyn_type "
              << (dyn_type ? dyn_type->get_name() : std::string("null")) << '\n';
  }
  std::uint32_t members = 0;
  if (object != nullptr && object->_d() == xtypes::EK_COMPLETE &&
      object->complete()._d() == xtypes::TK_STRUCTURE) {
    members = static_cast<std::uint32_t>(object->complete().struct_type().member_seq().size());
  } else if (object != nullptr && object->_d() == xtypes::EK_MINIMAL &&
             object->minimal()._d() == xtypes::TK_STRUCTURE) {
    members = static_cast<std::uint32_t>(object->minimal().struct_type().member_seq().size());
  } else if (dyn_type) {
    members = dyn_type->get_members_count();  // not a struct: nothing to lose
  }
  if (trace() && dyn_type) {
    std::cerr << "[introspect]   members " << dyn_type->get_members_count() << " of " << members
              << '\n';
  }
  if (dyn_type) types_.on_type_discovery(dyn_type->get_name(), dyn_type, members);
}

void IntrospectionParticipant::on_type_information_received(
    dds::DomainParticipant*, const eprosima::fastrtps::string_255 topic_name,
    const eprosima::fastrtps::string_255 type_name,
    const xtypes::TypeInformation& type_information) {
  if (trace()) {
    std::cerr << "[introspect] on_type_information_received topic " << topic_name << " type "
              << type_name << '\n';
  }
  types_.on_type_information(type_name.to_string(), type_information);
}

}  // namespace bcnav::tools::introspect
