// TypeResolver (see type_resolver.hpp).
#include "tools/introspect/type_resolver.hpp"

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include "idl/wire/participant.hpp"
#include "tools/introspect/idl_writer.hpp"

namespace bcnav::tools::introspect {

using eprosima::fastrtps::types::ReturnCode_t;

const char* to_string(TypeSource s) {
  switch (s) {
    case TypeSource::kTypeLookup:
      return "typelookup";
    case TypeSource::kDiscovery:
      return "discovery";
    case TypeSource::kGenerated:
      return "generated";
  }
  return "?";
}

TypeResolver::TypeResolver(eprosima::fastdds::dds::DomainParticipant* participant)
    : participant_(participant) {}

void TypeResolver::attach(eprosima::fastdds::dds::DomainParticipant* participant) {
  std::lock_guard lock(mutex_);
  participant_ = participant;
}

void TypeResolver::on_type_information(const std::string& type_name,
                                       const xtypes::TypeInformation& info) {
  std::lock_guard lock(mutex_);
  if (!info.complete().typeid_with_size().type_id()._d() &&
      !info.minimal().typeid_with_size().type_id()._d()) {
    return;  // an empty TypeInformation says nothing
  }
  informations_.emplace(type_name, info);
  changed_.notify_all();
}

void TypeResolver::on_type_discovery(const std::string& type_name, xtypes::DynamicType_ptr type,
                                     std::uint32_t expected_members) {
  if (!type) return;
  std::lock_guard lock(mutex_);
  // Fast DDS 2.9 builds this type from the one TypeObject in discovery, without the types it
  // depends on, and silently drops members of unknown type (LaserScan loses `header`): keep it
  // only as a last resort, and only when no member went missing.
  if (type->get_members_count() != expected_members) {
    incomplete_discovery_.insert(type_name);
    return;
  }
  discovered_.emplace(type_name, type);
  changed_.notify_all();
}

void TypeResolver::request_locked(const std::string& type_name) {
  if (participant_ == nullptr || requested_.count(type_name)) return;
  auto it = informations_.find(type_name);
  if (it == informations_.end()) return;
  requested_.insert(type_name);
  std::function<void(const std::string&, const xtypes::DynamicType_ptr)> callback =
      [this](const std::string& name, const xtypes::DynamicType_ptr type) {
        if (!type) return;
        std::lock_guard inner(mutex_);
        resolved_.emplace(name, ResolvedType{type, TypeSource::kTypeLookup});
        changed_.notify_all();
      };
  const xtypes::TypeInformation info = it->second;
  auto* participant = participant_;
  // register_remote_type may call back synchronously (type already known locally): release
  // the lock around it.
  mutex_.unlock();
  participant->register_remote_type(info, type_name, callback);
  mutex_.lock();
}

std::optional<ResolvedType> TypeResolver::resolve(const std::string& type_name,
                                                  std::chrono::milliseconds timeout,
                                                  bool allow_generated) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  {
    std::unique_lock lock(mutex_);
    while (true) {
      if (auto it = resolved_.find(type_name); it != resolved_.end()) return it->second;
      request_locked(type_name);
      if (auto it = resolved_.find(type_name); it != resolved_.end()) return it->second;
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout) {
        if (auto it = resolved_.find(type_name); it != resolved_.end()) return it->second;
        break;
      }
    }
    if (auto it = discovered_.find(type_name); it != discovered_.end()) {
      return resolved_.emplace(type_name, ResolvedType{it->second, TypeSource::kDiscovery})
          .first->second;
    }
  }
  if (!allow_generated) return std::nullopt;
  xtypes::DynamicType_ptr type = from_generated(type_name);
  if (!type) return std::nullopt;
  std::lock_guard lock(mutex_);
  return resolved_.emplace(type_name, ResolvedType{type, TypeSource::kGenerated}).first->second;
}

std::string TypeResolver::idl_of(const std::string& type_name, std::chrono::milliseconds timeout) {
  auto r = resolve(type_name, timeout);
  return r ? to_idl(r->type) : std::string();
}

xtypes::DynamicType_ptr TypeResolver::from_generated(const std::string& type_name) {
  wire::register_type_objects();
  auto* factory = xtypes::TypeObjectFactory::get_instance();
  const xtypes::TypeIdentifier* id = factory->get_type_identifier(type_name, true);
  if (id == nullptr) return xtypes::DynamicType_ptr();
  const xtypes::TypeObject* object = factory->get_type_object(type_name, true);
  if (object == nullptr) return xtypes::DynamicType_ptr();
  return factory->build_dynamic_type(type_name, id, object);
}

}  // namespace bcnav::tools::introspect
