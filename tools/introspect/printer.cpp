// DynamicData printers (see printer.hpp). Fast DDS 2.9's DynamicData addresses struct members by
// MemberId and array/sequence elements by index-as-MemberId; nested complex values are loaned.
#include "tools/introspect/printer.hpp"

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastrtps/types/MemberDescriptor.h>
#include <fastrtps/types/TypeDescriptor.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

namespace bcnav::tools::introspect {

namespace xt = eprosima::fastrtps::types;

std::string idl_kind_name(const xt::DynamicType_ptr& type);

namespace {

using Data = xt::DynamicData;

xt::DynamicType_ptr resolve_alias(xt::DynamicType_ptr t) {
  while (t && t->get_kind() == xt::TK_ALIAS) t = t->get_descriptor()->get_base_type();
  return t;
}

bool is_list(xt::TypeKind k) {
  return k == xt::TK_ARRAY || k == xt::TK_SEQUENCE;
}
bool is_complex(xt::TypeKind k) {
  return k == xt::TK_STRUCTURE || k == xt::TK_UNION || is_list(k) || k == xt::TK_MAP;
}

struct Member {
  std::string name;
  xt::MemberId id;
  xt::DynamicType_ptr type;
};

std::vector<Member> members_of(const xt::DynamicType_ptr& type) {
  std::map<xt::MemberId, xt::DynamicTypeMember*> all;
  type->get_all_members(all);
  std::vector<std::pair<std::uint32_t, Member>> v;
  for (auto& [id, m] : all) {
    v.push_back({m->get_descriptor()->get_index(),
                 {m->get_name(), id, resolve_alias(m->get_descriptor()->get_type())}});
  }
  std::sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<Member> out;
  for (auto& [i, m] : v) out.push_back(std::move(m));
  return out;
}

// A loaned nested value, returned to its parent when this goes out of scope.
class Loan {
 public:
  Loan(const Data& parent, xt::MemberId id)
      : parent_(const_cast<Data&>(parent)), data_(parent_.loan_value(id)) {}
  ~Loan() {
    if (data_ != nullptr) parent_.return_loaned_value(data_);
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;
  Data* get() const { return data_; }

 private:
  Data& parent_;
  Data* data_;
};

std::string format_float(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The text of the primitive (or string / enum) at `id` of `data`, whose type is `type`.
std::string primitive(const Data& d, xt::MemberId id, const xt::DynamicType_ptr& type) {
  switch (type->get_kind()) {
    case xt::TK_BOOLEAN: {
      bool v = false;
      d.get_bool_value(v, id);
      return v ? "true" : "false";
    }
    case xt::TK_BYTE: {
      xt::octet v = 0;
      d.get_byte_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_INT16: {
      std::int16_t v = 0;
      d.get_int16_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_INT32: {
      std::int32_t v = 0;
      d.get_int32_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_INT64: {
      std::int64_t v = 0;
      d.get_int64_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_UINT16: {
      std::uint16_t v = 0;
      d.get_uint16_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_UINT32: {
      std::uint32_t v = 0;
      d.get_uint32_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_UINT64: {
      std::uint64_t v = 0;
      d.get_uint64_value(v, id);
      return std::to_string(v);
    }
    case xt::TK_FLOAT32: {
      float v = 0;
      d.get_float32_value(v, id);
      return format_float(v, 7);
    }
    case xt::TK_FLOAT64: {
      double v = 0;
      d.get_float64_value(v, id);
      return format_float(v, 15);
    }
    case xt::TK_FLOAT128: {
      long double v = 0;
      d.get_float128_value(v, id);
      return format_float(static_cast<double>(v), 15);
    }
    case xt::TK_CHAR8: {
      char v = 0;
      d.get_char8_value(v, id);
      return std::string(1, v);
    }
    case xt::TK_STRING8: {
      std::string v;
      d.get_string_value(v, id);
      return v;
    }
    case xt::TK_ENUM: {
      std::string v;
      d.get_enum_value(v, id);
      return v;
    }
    default:
      return "<" + type->get_name() + ">";
  }
}

std::uint32_t item_count(const Data& list, const xt::DynamicType_ptr& type) {
  if (type->get_kind() == xt::TK_ARRAY) return type->get_total_bounds();
  return list.get_item_count();
}

std::string quote_if_string(const std::string& v, const xt::DynamicType_ptr& t) {
  return t->get_kind() == xt::TK_STRING8 ? "\"" + v + "\"" : v;
}

void text_of(const Data& d, const xt::DynamicType_ptr& type, const PrintOptions& o, int depth,
             std::ostringstream& out);

// The members of a struct, or the elements of a list, each on its own line(s).
void text_list(const Data& list, const xt::DynamicType_ptr& type, const PrintOptions& o, int depth,
               const std::string& label, std::ostringstream& out) {
  const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  const auto elem = resolve_alias(type->get_descriptor()->get_element_type());
  const std::uint32_t n = item_count(list, type);
  const std::uint32_t shown =
      o.full ? n : std::min<std::uint32_t>(n, static_cast<std::uint32_t>(o.max_items));
  const std::string more = shown < n ? "… (" + std::to_string(n) + " items)" : "";
  if (!is_complex(elem->get_kind())) {
    out << indent << label << ": [";
    for (std::uint32_t i = 0; i < shown; ++i) {
      out << (i ? ", " : "") << quote_if_string(primitive(list, i, elem), elem);
    }
    if (!more.empty()) out << (shown ? ", " : "") << more;
    out << "]\n";
    return;
  }
  out << indent << label << ": (" << n << " items)\n";
  for (std::uint32_t i = 0; i < shown; ++i) {
    Loan item(list, i);
    if (item.get() == nullptr) continue;
    out << indent << "  [" << i << "]:\n";
    text_of(*item.get(), elem, o, depth + 2, out);
  }
  if (!more.empty()) out << indent << "  " << more << '\n';
}

void text_of(const Data& d, const xt::DynamicType_ptr& type, const PrintOptions& o, int depth,
             std::ostringstream& out) {
  const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
  for (const auto& m : members_of(type)) {
    const xt::TypeKind k = m.type->get_kind();
    if (!is_complex(k)) {
      out << indent << m.name << ": " << quote_if_string(primitive(d, m.id, m.type), m.type)
          << '\n';
      continue;
    }
    Loan child(d, m.id);
    if (child.get() == nullptr) {
      out << indent << m.name << ": <unavailable>\n";
    } else if (is_list(k)) {
      text_list(*child.get(), m.type, o, depth, m.name, out);
    } else if (k == xt::TK_STRUCTURE) {
      out << indent << m.name << ":\n";
      text_of(*child.get(), m.type, o, depth + 1, out);
    } else {
      out << indent << m.name << ": <" << m.type->get_name() << ">\n";
    }
  }
}

// CSV: columns and cells from the same walk. `d` is null for the header.
void csv_walk(const Data* d, const xt::DynamicType_ptr& type, const PrintOptions& o,
              const std::string& prefix, std::vector<std::string>& header,
              std::vector<std::string>& cells);

void csv_value(const Data* parent, xt::MemberId id, const xt::DynamicType_ptr& t,
               const PrintOptions& o, const std::string& path, std::vector<std::string>& header,
               std::vector<std::string>& cells) {
  const xt::TypeKind k = t->get_kind();
  if (!is_complex(k)) {
    header.push_back(path);
    cells.push_back(parent ? primitive(*parent, id, t) : std::string());
    return;
  }
  std::unique_ptr<Loan> child;
  if (parent != nullptr) child = std::make_unique<Loan>(*parent, id);
  const Data* c = child ? child->get() : nullptr;
  if (k == xt::TK_STRUCTURE) {
    csv_walk(c, t, o, path + ".", header, cells);
    return;
  }
  if (!is_list(k)) {
    header.push_back(path);
    cells.push_back(std::string());
    return;
  }
  const auto elem = resolve_alias(t->get_descriptor()->get_element_type());
  std::uint32_t columns = 0;
  std::uint32_t present = 0;
  if (k == xt::TK_ARRAY) {
    const std::uint32_t n = t->get_total_bounds();
    columns = o.full ? n : std::min<std::uint32_t>(n, static_cast<std::uint32_t>(o.max_items));
    present = columns;
  } else {
    const std::uint32_t bound = t->get_bounds(0);
    const bool bounded = bound != 0 && bound != 0xFFFFFFFFu;
    columns = (o.full && bounded) ? bound : static_cast<std::uint32_t>(o.max_items);
    if (bounded) columns = std::min(columns, bound);
    present = c ? std::min(c->get_item_count(), columns) : 0;
    header.push_back(path + ".size");
    cells.push_back(c ? std::to_string(c->get_item_count()) : std::string());
  }
  for (std::uint32_t i = 0; i < columns; ++i) {
    const std::string p = path + "." + std::to_string(i);
    csv_value(c && i < present ? c : nullptr, i, elem, o, p, header, cells);
  }
}

void csv_walk(const Data* d, const xt::DynamicType_ptr& type, const PrintOptions& o,
              const std::string& prefix, std::vector<std::string>& header,
              std::vector<std::string>& cells) {
  for (const auto& m : members_of(type)) {
    csv_value(d, m.id, m.type, o, prefix + m.name, header, cells);
  }
}

}  // namespace

std::string to_text(const Data& data, const xt::DynamicType_ptr& type,
                    const PrintOptions& options) {
  std::ostringstream out;
  text_of(data, resolve_alias(type), options, 0, out);
  return out.str();
}

std::string field_text(const Data& data, const xt::DynamicType_ptr& root, const std::string& path,
                       const PrintOptions& options) {
  if (path.empty()) return to_text(data, root, options);
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  // Walk down, keeping every loan alive until the end (a nested loan needs its parent's).
  std::vector<std::unique_ptr<Loan>> loans;
  const Data* cur = &data;
  xt::DynamicType_ptr type = resolve_alias(root);
  std::string walked;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    xt::MemberId id = 0;
    xt::DynamicType_ptr next;
    if (type->get_kind() == xt::TK_STRUCTURE) {
      bool found = false;
      for (const auto& m : members_of(type)) {
        if (m.name == part) {
          id = m.id;
          next = m.type;
          found = true;
          break;
        }
      }
      if (!found) {
        throw std::invalid_argument("field '" + path + "': " + type->get_name() +
                                    (walked.empty() ? "" : " (at " + walked + ")") +
                                    " has no member '" + part + "'");
      }
    } else if (is_list(type->get_kind())) {
      std::size_t used = 0;
      unsigned long index = 0;
      try {
        index = std::stoul(part, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != part.size() || part.empty()) {
        throw std::invalid_argument("field '" + path + "': '" + walked + "' is a list, '" + part +
                                    "' is not an index");
      }
      const std::uint32_t n = item_count(*cur, type);
      if (index >= n) {
        throw std::invalid_argument("field '" + path + "': index " + part + " out of range, '" +
                                    walked + "' has " + std::to_string(n) + " items");
      }
      id = static_cast<xt::MemberId>(index);
      next = resolve_alias(type->get_descriptor()->get_element_type());
    } else {
      throw std::invalid_argument("field '" + path + "': '" + walked + "' is a " +
                                  idl_kind_name(type) + ", it has no field '" + part + "'");
    }
    walked += (walked.empty() ? "" : ".") + part;
    if (!is_complex(next->get_kind())) {
      if (!last) {
        throw std::invalid_argument("field '" + path + "': '" + walked + "' is a " +
                                    idl_kind_name(next) + ", it has no field '" + parts[i + 1] +
                                    "'");
      }
      return primitive(*cur, id, next);
    }
    loans.push_back(std::make_unique<Loan>(*cur, id));
    if (loans.back()->get() == nullptr)
      throw std::invalid_argument("field '" + path + "': cannot read '" + walked + "'");
    cur = loans.back()->get();
    type = next;
  }
  std::ostringstream out;
  if (is_list(type->get_kind())) {
    text_list(*cur, type, options, 0, parts.back(), out);
  } else {
    text_of(*cur, type, options, 0, out);
  }
  return out.str();
}

std::string idl_kind_name(const xt::DynamicType_ptr& type) {
  return type ? type->get_name() : std::string("?");
}

std::vector<std::string> csv_header(const xt::DynamicType_ptr& type, const PrintOptions& options) {
  std::vector<std::string> header, cells;
  csv_walk(nullptr, resolve_alias(type), options, "", header, cells);
  return header;
}

std::vector<std::string> csv_row(const Data& data, const xt::DynamicType_ptr& type,
                                 const PrintOptions& options) {
  std::vector<std::string> header, cells;
  csv_walk(&data, resolve_alias(type), options, "", header, cells);
  return cells;
}

std::string csv_line(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      out += c;
    } else {
      out += '"';
      for (char ch : c) {
        if (ch == '"') out += '"';
        out += ch;
      }
      out += '"';
    }
  }
  return out;
}

}  // namespace bcnav::tools::introspect
