#include "idl/wire/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <mutex>

#include "bcnav_msgs/ActivationsTypeObject.h"
#include "bcnav_msgs/CameraFrameTypeObject.h"
#include "bcnav_msgs/ContactTypeObject.h"
#include "bcnav_msgs/ControllerStatusTypeObject.h"
#include "bcnav_msgs/DriveCommandTypeObject.h"
#include "bcnav_msgs/LaserScanTypeObject.h"
#include "bcnav_msgs/Pose2DTypeObject.h"
#include "bcnav_msgs/SampleHeaderTypeObject.h"
#include "bcnav_msgs/SimTickTypeObject.h"

namespace bcnav::wire {

void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerSampleHeaderTypes();
    registerLaserScanTypes();
    registerCameraFrameTypes();
    registerPose2DTypes();
    registerContactTypes();
    registerDriveCommandTypes();
    registerSimTickTypes();
    registerActivationsTypes();
    registerControllerStatusTypes();
  });
}

Participant::Participant(const ParticipantOptions& options) : domain_(options.domain) {
  register_type_objects();
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(options.name);
  // Every bcnav participant answers TypeLookup requests, so a tool can decode its types
  // without having been built with them.
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
  qos.wire_protocol().builtin.typelookup_config.use_client = options.type_lookup_client;
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(options.domain), qos);
  if (participant_ == nullptr) {
    throw std::runtime_error("cannot create DDS participant on domain " +
                             std::to_string(options.domain));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic& Participant::topic(const TopicSpec& spec, dds::TypeSupport type) {
  const std::string name(spec.name);
  if (auto* existing = dynamic_cast<dds::Topic*>(participant_->lookup_topicdescription(name))) {
    return *existing;
  }
  // Type information travels in discovery so TypeLookup clients can ask for the TypeObject.
  // The TypeObject itself does not: a Fast DDS 2.9 participant that receives a complete
  // TypeObject in discovery builds a DynamicType from it inside discovery, and for a type with
  // a sequence of structs (ControllerStatus) that crashes the receiver (TypeObjectFactory::
  // get_sequence_identifier, seen with bcnav-topic; tests/integration/test_topic_tool.cpp
  // runs the tools against a controller for this reason). TypeLookup replies do not take
  // that path.
  type->auto_fill_type_information(true);
  type->auto_fill_type_object(false);
  if (type.register_type(participant_, std::string(spec.type_name)) !=
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      participant_->find_type(std::string(spec.type_name)).empty()) {
    throw std::runtime_error("cannot register DDS type " + std::string(spec.type_name));
  }
  dds::Topic* t =
      participant_->create_topic(name, std::string(spec.type_name), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("cannot create DDS topic " + name);
  return *t;
}

}  // namespace bcnav::wire
