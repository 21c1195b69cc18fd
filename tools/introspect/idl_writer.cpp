// to_idl (see idl_writer.hpp).
#include "tools/introspect/idl_writer.hpp"

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>
#include <fastrtps/types/TypeObjectFactory.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace bcnav::tools::introspect {

namespace xt = eprosima::fastrtps::types;

namespace {

std::vector<std::string> split_scope(const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = name.find("::", start);
    parts.push_back(name.substr(start, pos - start));
    if (pos == std::string::npos) break;
    start = pos + 2;
  }
  return parts;
}

// Members in declaration order (get_all_members is keyed by id, which need not be the order).
std::vector<const xt::MemberDescriptor*> members_of(const xt::DynamicType_ptr& type) {
  std::map<xt::MemberId, xt::DynamicTypeMember*> members;
  type->get_all_members(members);
  std::vector<const xt::MemberDescriptor*> out;
  for (auto& [id, m] : members) out.push_back(m->get_descriptor());
  std::sort(out.begin(), out.end(),
            [](auto* a, auto* b) { return a->get_index() < b->get_index(); });
  return out;
}

bool is_named(xt::TypeKind k) {
  return k == xt::TK_STRUCTURE || k == xt::TK_ENUM || k == xt::TK_UNION || k == xt::TK_ALIAS ||
         k == xt::TK_BITMASK;
}

// Fast DDS 2.9 does not always copy the extensibility flags of a TypeObject into the
// DynamicType's annotations; the complete TypeObject in the factory has them.
std::string extensibility(const xt::DynamicType_ptr& type) {
  const xt::TypeDescriptor* d = type->get_descriptor();
  if (d->annotation_is_mutable()) return "@mutable";
  if (d->annotation_is_final()) return "@final";
  if (d->annotation_is_appendable()) return "@appendable";
  const xt::TypeObject* obj =
      xt::TypeObjectFactory::get_instance()->get_type_object(type->get_name(), true);
  if (obj != nullptr && obj->_d() == xt::EK_COMPLETE && obj->complete()._d() == xt::TK_STRUCTURE) {
    const auto& flags = obj->complete().struct_type().struct_flags();
    if (flags.IS_MUTABLE()) return "@mutable";
    if (flags.IS_FINAL()) return "@final";
    if (flags.IS_APPENDABLE()) return "@appendable";
  }
  return "@appendable";  // the XTypes default when nothing is said
}

// Fast DDS 2.9 loses names of nested types: from generated TypeObjects a member's struct is
// named without its modules ("SampleHeader"), and through TypeLookup a dependency is named
// "type_<hex>_<n>". Both are put in the module of the type that uses them; a synthetic name
// becomes <User>_<member> so the text is the same on every run.
}  // namespace
std::string idl_type_name(const xt::DynamicType_ptr& type,
                          const std::function<std::string(const xt::DynamicType_ptr&)>& named);
namespace {

bool synthetic_name(const std::string& n) {
  return n.rfind("type_", 0) == 0 && n.find("::") == std::string::npos && n.size() > 20;
}

std::string scope_of(const std::string& name) {
  const auto pos = name.rfind("::");
  return pos == std::string::npos ? std::string() : name.substr(0, pos + 2);
}

class IdlWriter {
 public:
  std::string run(const xt::DynamicType_ptr& root) {
    visit(root);
    return out_.str();
  }

 private:
  std::string name_of(const xt::DynamicType_ptr& type) const {
    auto it = names_.find(type->get_name());
    return it == names_.end() ? type->get_name() : it->second;
  }

  void visit(const xt::DynamicType_ptr& type, const std::string& user = "",
             const std::string& member = "") {
    if (!type) return;
    const xt::TypeKind k = type->get_kind();
    if (k == xt::TK_SEQUENCE || k == xt::TK_ARRAY) {
      visit(type->get_descriptor()->get_element_type(), user, member);
      return;
    }
    if (k == xt::TK_MAP) {
      visit(type->get_descriptor()->get_key_element_type(), user, member);
      visit(type->get_descriptor()->get_element_type(), user, member);
      return;
    }
    if (!is_named(k)) return;
    const std::string raw = type->get_name();
    if (!names_.count(raw) && !user.empty()) {
      if (synthetic_name(raw)) {
        const std::string local =
            user.substr(user.rfind(':') == std::string::npos ? 0 : user.rfind(':') + 1);
        names_[raw] = scope_of(user) + local + "_" + member;
      } else if (raw.find("::") == std::string::npos) {
        names_[raw] = scope_of(user) + raw;
      }
    }
    const std::string name = name_of(type);
    if (done_.count(name) || in_progress_.count(name)) return;
    in_progress_.insert(name);
    if (k == xt::TK_STRUCTURE || k == xt::TK_UNION) {
      if (auto base = type->get_descriptor()->get_base_type()) visit(base, name, "base");
      for (auto* m : members_of(type)) visit(m->get_type(), name, m->get_name());
    } else if (k == xt::TK_ALIAS) {
      visit(type->get_descriptor()->get_base_type(), name, "base");
    }
    in_progress_.erase(name);
    done_.insert(name);
    emit(type);
  }

  void emit(const xt::DynamicType_ptr& type) {
    const auto scope = split_scope(name_of(type));
    std::string indent;
    for (std::size_t i = 0; i + 1 < scope.size(); ++i) {
      out_ << indent << "module " << scope[i] << " {\n";
      indent += "  ";
    }
    const std::string& local = scope.back();
    const xt::TypeKind k = type->get_kind();
    if (k == xt::TK_STRUCTURE) {
      out_ << indent << extensibility(type) << '\n' << indent << "struct " << local;
      if (auto base = type->get_descriptor()->get_base_type()) out_ << " : " << name_of(base);
      out_ << " {\n";
      for (auto* m : members_of(type)) {
        out_ << indent << "  " << (m->annotation_is_key() ? "@key " : "")
             << decl(m->get_type(), m->get_name()) << ";\n";
      }
      out_ << indent << "};\n";
    } else if (k == xt::TK_ENUM) {
      out_ << indent << "enum " << local << " {\n";
      const auto members = members_of(type);
      for (std::size_t i = 0; i < members.size(); ++i) {
        out_ << indent << "  " << members[i]->get_name() << (i + 1 < members.size() ? ",\n" : "\n");
      }
      out_ << indent << "};\n";
    } else if (k == xt::TK_UNION) {
      out_ << indent << "union " << local << " switch ("
           << spell(type->get_descriptor()->get_discriminator_type()) << ") {\n";
      for (auto* m : members_of(type)) {
        if (m->is_default_union_value()) {
          out_ << indent << "  default:\n";
        } else {
          for (auto label : m->get_union_labels()) out_ << indent << "  case " << label << ":\n";
        }
        out_ << indent << "    " << decl(m->get_type(), m->get_name()) << ";\n";
      }
      out_ << indent << "};\n";
    } else if (k == xt::TK_ALIAS) {
      out_ << indent << "typedef " << decl(type->get_descriptor()->get_base_type(), local) << ";\n";
    } else if (k == xt::TK_BITMASK) {
      out_ << indent << "bitmask " << local << " {\n";
      const auto members = members_of(type);
      for (std::size_t i = 0; i < members.size(); ++i) {
        out_ << indent << "  " << members[i]->get_name() << (i + 1 < members.size() ? ",\n" : "\n");
      }
      out_ << indent << "};\n";
    }
    for (std::size_t i = 0; i + 1 < scope.size(); ++i) {
      indent.resize(indent.size() - 2);
      out_ << indent << "};\n";
    }
    out_ << '\n';
  }

  // "float ranges_m[1440]": arrays put their bounds after the member name.
  std::string decl(const xt::DynamicType_ptr& type, const std::string& name) const {
    if (type && type->get_kind() == xt::TK_ARRAY) {
      std::string dims;
      for (std::uint32_t i = 0; i < type->get_bounds_size(); ++i) {
        dims += "[" + std::to_string(type->get_bounds(i)) + "]";
      }
      return spell(type->get_descriptor()->get_element_type()) + " " + name + dims;
    }
    return spell(type) + " " + name;
  }

  std::string spell(const xt::DynamicType_ptr& type) const {
    return idl_type_name(type, [this](const xt::DynamicType_ptr& t) { return name_of(t); });
  }

  std::map<std::string, std::string> names_;  // Fast DDS name -> name written
  std::ostringstream out_;
  std::set<std::string> done_;
  std::set<std::string> in_progress_;  // a recursive type through a sequence: emit it once
};

}  // namespace

std::string idl_type_name(const xt::DynamicType_ptr& type) {
  return idl_type_name(type, [](const xt::DynamicType_ptr& t) { return t->get_name(); });
}

std::string idl_type_name(const xt::DynamicType_ptr& type,
                          const std::function<std::string(const xt::DynamicType_ptr&)>& named) {
  if (!type) throw std::invalid_argument("to_idl: a member has no type");
  const xt::TypeKind k = type->get_kind();
  // Fast DDS marks an unbounded string or sequence with a bound of 0 (or all ones).
  auto bound = [&](std::uint32_t b) {
    return (b == xt::BOUND_UNLIMITED || b == 0xFFFFFFFFu) ? std::string() : std::to_string(b);
  };
  switch (k) {
    case xt::TK_BOOLEAN:
      return "boolean";
    case xt::TK_BYTE:
      return "octet";
    case xt::TK_INT16:
      return "int16";
    case xt::TK_INT32:
      return "int32";
    case xt::TK_INT64:
      return "int64";
    case xt::TK_UINT16:
      return "uint16";
    case xt::TK_UINT32:
      return "uint32";
    case xt::TK_UINT64:
      return "uint64";
    case xt::TK_FLOAT32:
      return "float";
    case xt::TK_FLOAT64:
      return "double";
    case xt::TK_FLOAT128:
      return "long double";
    case xt::TK_CHAR8:
      return "char";
    case xt::TK_CHAR16:
      return "wchar";
    case xt::TK_STRING8:
    case xt::TK_STRING16: {
      const std::string b = bound(type->get_bounds(0));
      const char* base = k == xt::TK_STRING8 ? "string" : "wstring";
      return b.empty() ? base : std::string(base) + "<" + b + ">";
    }
    case xt::TK_SEQUENCE: {
      const std::string b = bound(type->get_bounds(0));
      const std::string e = idl_type_name(type->get_descriptor()->get_element_type(), named);
      return b.empty() ? "sequence<" + e + ">" : "sequence<" + e + ", " + b + ">";
    }
    case xt::TK_MAP: {
      const std::string b = bound(type->get_bounds(0));
      const std::string kk = idl_type_name(type->get_descriptor()->get_key_element_type(), named);
      const std::string e = idl_type_name(type->get_descriptor()->get_element_type(), named);
      return "map<" + kk + ", " + e + (b.empty() ? "" : ", " + b) + ">";
    }
    case xt::TK_ARRAY:
      // An anonymous array outside a member (sequence<float[3]>) has no IDL spelling.
      throw std::invalid_argument("to_idl: anonymous array type '" + type->get_name() +
                                  "' outside a member declaration");
    case xt::TK_STRUCTURE:
    case xt::TK_ENUM:
    case xt::TK_UNION:
    case xt::TK_ALIAS:
    case xt::TK_BITMASK:
      return named(type);
    default:
      throw std::invalid_argument("to_idl: type '" + type->get_name() + "' has kind " +
                                  std::to_string(static_cast<int>(k)) + ", not expressible here");
  }
}

std::string to_idl(const xt::DynamicType_ptr& type) {
  if (!type) throw std::invalid_argument("to_idl: null type");
  return IdlWriter().run(type);
}

}  // namespace bcnav::tools::introspect
