#include "idl/wire/participant.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <fstream>
#include <map>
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
#include "idl/wire/participant_id.hpp"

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

namespace {

// An absolute path to `name` in `dir`; throws naming the file when it cannot be read.
std::string readable_file(const std::string& dir, const std::string& name) {
  namespace fs = std::filesystem;
  const std::string path = fs::absolute(fs::path(dir) / name).lexically_normal().string();
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw std::runtime_error("--secure " + dir + ": " + path +
                             " is missing (make the folder with tools/make-secure-dir.sh)");
  }
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  if (!fs::is_regular_file(path, ec) || !in || !in.get(c)) {
    throw std::runtime_error("--secure " + dir + ": cannot read " + path);
  }
  return path;
}

}  // namespace

dds::DomainParticipantQos base_participant_qos(const std::string& name) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  factory->load_profiles();  // an XML file's default profile, if there is one
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(name);
  // Transports: Fast DDS's defaults (shared memory on one machine, UDPv4). UDPv4 alone was
  // tried and not kept (docs/reliability.md, "a restarted peer that was never reached").
  return qos;
}

namespace {

// The ids of this process's participants (Fast DDS refuses a second participant with an id
// already used in the process), and the mutex that also orders their choice.
std::mutex& id_mutex() {
  static std::mutex m;
  return m;
}
std::map<const dds::DomainParticipant*, int>& ids_in_use() {
  static std::map<const dds::DomainParticipant*, int> ids;
  return ids;
}

// Held while a process chooses an id and creates its participant, so that two processes
// starting on one domain at the same moment do not take the same id. flock(): released when
// the process dies, however it dies.
class DomainIdLock {
 public:
  explicit DomainIdLock(int domain) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("bcnav-participant-ids-" + std::to_string(domain) + ".lock");
    fd_ = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd_ >= 0 && flock(fd_, LOCK_EX) != 0) {
      close(fd_);
      fd_ = -1;  // unlocked: the choice is still made, only not ordered with other processes
    }
  }
  ~DomainIdLock() {
    if (fd_ >= 0) close(fd_);  // closing releases the lock
  }
  DomainIdLock(const DomainIdLock&) = delete;
  DomainIdLock& operator=(const DomainIdLock&) = delete;

 private:
  int fd_ = -1;
};

UnicastPortRule port_rule(const dds::DomainParticipantQos& qos) {
  const auto& p = qos.wire_protocol().port;
  return UnicastPortRule{.base = p.portBase,
                         .domain_gain = p.domainIDGain,
                         .participant_gain = p.participantIDGain,
                         .metatraffic_offset = p.offsetd1,
                         .user_offset = p.offsetd3};
}

}  // namespace

dds::DomainParticipant* create_domain_participant(int domain, dds::DomainParticipantQos qos,
                                                  dds::DomainParticipantListener* listener,
                                                  const dds::StatusMask& mask) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const auto dds_domain = static_cast<dds::DomainId_t>(domain);
  if (qos.wire_protocol().participant_id >= 0) {
    return factory->create_participant(dds_domain, qos, listener, mask);
  }
  std::lock_guard lock(id_mutex());
  const DomainIdLock others(domain);
  std::set<int> taken;
  for (const auto& [p, id] : ids_in_use()) taken.insert(id);
  const std::optional<int> id = unused_participant_id(domain, port_rule(qos), "/dev/shm", taken);
  if (!id) {
    static std::once_flag once;
    std::call_once(once, [domain] {
      std::fprintf(stderr,
                   "bcnav: every participant id of DDS domain %d has shared-memory ports left by "
                   "processes that died; `fastdds shm clean` removes them (docs/reliability.md). "
                   "Fast DDS chooses the id: a peer of a process that died may not reach its "
                   "successor\n",
                   domain);
    });
    return factory->create_participant(dds_domain, qos, listener, mask);
  }
  qos.wire_protocol().participant_id = *id;
  dds::DomainParticipant* p = factory->create_participant(dds_domain, qos, listener, mask);
  if (p != nullptr) ids_in_use()[p] = *id;
  return p;
}

void delete_domain_participant(dds::DomainParticipant* participant) {
  if (participant == nullptr) return;
  // Under the mutex: its id is free for a new participant only once it no longer exists.
  std::lock_guard lock(id_mutex());
  participant->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  ids_in_use().erase(participant);
}

SecureFiles secure_files(const std::string& dir, const std::string& identity) {
  const auto* known = std::find(std::begin(kSecureIdentities), std::end(kSecureIdentities),
                                std::string_view(identity));
  if (known == std::end(kSecureIdentities)) {
    throw std::runtime_error("--secure: unknown identity '" + identity +
                             "' (sim, controller, recorder or inspector)");
  }
  if (dir.empty()) throw std::runtime_error("--secure: empty folder name");
  SecureFiles f;
  f.identity_ca = readable_file(dir, "ca_cert.pem");
  f.certificate = readable_file(dir, identity + "_cert.pem");
  f.private_key = readable_file(dir, identity + "_key.pem");
  f.governance = readable_file(dir, "governance.p7s");
  f.permissions = readable_file(dir, "permissions_" + identity + ".p7s");
  f.permissions_ca = f.identity_ca;
  return f;
}

void apply_security(dds::DomainParticipantQos& qos, const std::string& dir,
                    const std::string& identity) {
  const SecureFiles f = secure_files(dir, identity);
  auto& props = qos.properties().properties();
  auto set = [&props](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(auth + "identity_ca", "file://" + f.identity_ca);
  set(auth + "identity_certificate", "file://" + f.certificate);
  set(auth + "private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", "file://" + f.permissions_ca);
  set(access + "governance", "file://" + f.governance);
  set(access + "permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string security_off_warning(int domain) {
  return "DDS security off: anyone on domain " + std::to_string(domain) +
         " can read the sensors and drive the robot (use --secure DIR)";
}

void warn_if_insecure(const char* program, const std::string& secure_dir, int domain) {
  if (!secure_dir.empty()) return;
  std::fprintf(stderr, "%s: %s\n", program, security_off_warning(domain).c_str());
  std::fflush(stderr);
}

std::string Participant::refusal_hint(bool writer) const {
  if (identity_.empty()) return "";
  return std::string(" (DDS-Security: identity '") + identity_ + "' may not " +
         (writer ? "publish" : "subscribe to") + " it, see its permissions)";
}

Participant::Participant(const ParticipantOptions& options)
    : domain_(options.domain), identity_(options.secure_dir.empty() ? "" : options.identity) {
  register_type_objects();
  dds::DomainParticipantQos qos = base_participant_qos(options.name);
  if (!options.secure_dir.empty()) apply_security(qos, options.secure_dir, options.identity);
  // Every bcnav participant answers TypeLookup requests, so a tool can decode its types
  // without having been built with them.
  qos.wire_protocol().builtin.typelookup_config.use_server = true;
  qos.wire_protocol().builtin.typelookup_config.use_client = options.type_lookup_client;
  participant_ = create_domain_participant(options.domain, qos);
  if (participant_ == nullptr) {
    throw std::runtime_error(
        "cannot create DDS participant on domain " + std::to_string(options.domain) +
        (identity_.empty() ? std::string()
                           : " (DDS-Security refused identity '" + identity_ + "' of " +
                                 options.secure_dir + ": see the middleware's log above)"));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw std::runtime_error("cannot create DDS publisher/subscriber");
  }
}

Participant::~Participant() {
  delete_domain_participant(participant_);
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
