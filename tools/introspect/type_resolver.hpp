// TypeResolver: an XTypes DynamicType for a discovered type name, and which source gave it.
//
// Order of attempts (resolve()):
//  1. TypeLookup: the TypeInformation a remote endpoint announced (seen in endpoint discovery or
//     on_type_information_received) is handed to DomainParticipant::register_remote_type, which
//     asks the remote TypeLookup server for the TypeObjects and builds the DynamicType.
//  2. Discovery: a TypeObject (v1) carried in the endpoint's discovery data, delivered by
//     on_type_discovery together with a DynamicType Fast DDS built from it.
//  3. Generated: the TypeObjects compiled into this program (bcnav::wire::register_type_objects)
//     — only bcnav's own types, and only after the other two failed within the timeout, because
//     once registered they shadow what the wire says in Fast DDS's global TypeObjectFactory.
//
// The callbacks may come on any Fast DDS thread; register_remote_type is called from the
// thread that calls resolve(), never from a listener (Fast DDS would deadlock on its own lock).
#pragma once

#include <fastrtps/types/DynamicTypePtr.h>
#include <fastrtps/types/TypeObject.h>
#include <fastrtps/types/TypesBase.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace bcnav::tools::introspect {

namespace xtypes = eprosima::fastrtps::types;

enum class TypeSource { kTypeLookup, kDiscovery, kGenerated };
const char* to_string(TypeSource s);  // "typelookup", "discovery", "generated"

struct ResolvedType {
  xtypes::DynamicType_ptr type;
  TypeSource source;
};

class TypeResolver {
 public:
  // `participant` must have the TypeLookup client on (IntrospectionParticipant does that).
  explicit TypeResolver(eprosima::fastdds::dds::DomainParticipant* participant = nullptr);
  void attach(eprosima::fastdds::dds::DomainParticipant* participant);

  // Feeds (listener threads).
  void on_type_information(const std::string& type_name, const xtypes::TypeInformation& info);
  // `expected_members`: the member count of the TypeObject the type was built from.
  void on_type_discovery(const std::string& type_name, xtypes::DynamicType_ptr type,
                         std::uint32_t expected_members);

  // The DynamicType of `type_name`, trying TypeLookup and discovery for up to `timeout`, then
  // (if allow_generated) bcnav's generated TypeObjects. nullopt when all failed. Cached.
  std::optional<ResolvedType> resolve(const std::string& type_name,
                                      std::chrono::milliseconds timeout,
                                      bool allow_generated = true);

  // OMG IDL of `type_name` and every type it uses (to_idl); empty when it cannot be resolved.
  // The recorder embeds this as the MCAP schema.
  std::string idl_of(const std::string& type_name,
                     std::chrono::milliseconds timeout = std::chrono::seconds(3));

  // The DynamicType built from bcnav's generated TypeObjects alone (registers them first);
  // null if `type_name` is not a bcnav type. For tests and the fallback.
  static xtypes::DynamicType_ptr from_generated(const std::string& type_name);

 private:
  void request_locked(const std::string& type_name);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, xtypes::TypeInformation> informations_;
  std::set<std::string> requested_;
  std::map<std::string, ResolvedType> resolved_;
  std::map<std::string, xtypes::DynamicType_ptr> discovered_;  // complete on_type_discovery types
  std::set<std::string> incomplete_discovery_;
};

}  // namespace bcnav::tools::introspect
