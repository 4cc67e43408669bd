#include "json_codec.hpp"

#include <skytrack/protocol/wire.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

namespace skytrack::protocol::tools {
namespace {

// A float shown with its shortest exact decimal form (0.95, not 0.949999988079071).
double readable(float v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc{}) return static_cast<double>(v);
  double out = 0;
  std::from_chars(buf.data(), end, out);
  return out;
}

template <class T>
T read_at(const std::uint8_t* p) {
  T v{};
  std::memcpy(&v, p, sizeof v);
  return v;
}

Json element(FieldType type, const std::uint8_t* p) {
  switch (type) {
    case FieldType::uint8: return read_at<std::uint8_t>(p);
    case FieldType::int8: return read_at<std::int8_t>(p);
    case FieldType::uint16: return read_at<std::uint16_t>(p);
    case FieldType::int16: return read_at<std::int16_t>(p);
    case FieldType::uint32: return read_at<std::uint32_t>(p);
    case FieldType::int32: return read_at<std::int32_t>(p);
    case FieldType::uint64: return read_at<std::uint64_t>(p);
    case FieldType::int64: return read_at<std::int64_t>(p);
    case FieldType::float32: {
      const auto v = read_at<float>(p);
      return std::isfinite(v) ? Json(readable(v)) : Json(nullptr);
    }
    case FieldType::float64: {
      const auto v = read_at<double>(p);
      return std::isfinite(v) ? Json(v) : Json(nullptr);
    }
    case FieldType::char_: return std::string(1, static_cast<char>(*p));
  }
  return nullptr;
}

template <class T>
expected<void, std::string> put_integer(const Json& v, std::uint8_t* p) {
  if (v.is_boolean()) {
    const T x = v.get<bool>() ? 1 : 0;
    std::memcpy(p, &x, sizeof x);
    return {};
  }
  if (!v.is_number_integer() && !v.is_number_unsigned()) return unexpected(std::string{"expects an integer"});
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) return unexpected(std::string{"value out of range"});
    const T x = static_cast<T>(u);
    std::memcpy(p, &x, sizeof x);
    return {};
  }
  const auto s = v.get<std::int64_t>();
  if (s < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
      (s > 0 && static_cast<std::uint64_t>(s) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))) {
    return unexpected(std::string{"value out of range"});
  }
  const T x = static_cast<T>(s);
  std::memcpy(p, &x, sizeof x);
  return {};
}

template <class T>
expected<void, std::string> put_float(const Json& v, std::uint8_t* p) {
  T x{};
  if (v.is_null()) {
    x = std::numeric_limits<T>::quiet_NaN();
  } else if (v.is_number()) {
    x = static_cast<T>(v.get<double>());
  } else {
    return unexpected(std::string{"expects a number (or null for NaN)"});
  }
  std::memcpy(p, &x, sizeof x);
  return {};
}

expected<void, std::string> put_element(FieldType type, const Json& v, std::uint8_t* p) {
  switch (type) {
    case FieldType::uint8: return put_integer<std::uint8_t>(v, p);
    case FieldType::int8: return put_integer<std::int8_t>(v, p);
    case FieldType::uint16: return put_integer<std::uint16_t>(v, p);
    case FieldType::int16: return put_integer<std::int16_t>(v, p);
    case FieldType::uint32: return put_integer<std::uint32_t>(v, p);
    case FieldType::int32: return put_integer<std::int32_t>(v, p);
    case FieldType::uint64: return put_integer<std::uint64_t>(v, p);
    case FieldType::int64: return put_integer<std::int64_t>(v, p);
    case FieldType::float32: return put_float<float>(v, p);
    case FieldType::float64: return put_float<double>(v, p);
    case FieldType::char_: return put_integer<std::uint8_t>(v, p);
  }
  return unexpected(std::string{"unknown field type"});
}

expected<void, std::string> put_field(const FieldInfo& f, const Json& v, std::uint8_t* payload) {
  std::uint8_t* p = payload + f.wire_offset;
  const std::size_t size = size_of(f.type);
  if (f.array_length == 0) return put_element(f.type, v, p);
  if (f.type == FieldType::char_) {
    if (!v.is_string()) return unexpected(std::string{"expects a string"});
    const auto& s = v.get_ref<const std::string&>();
    if (s.size() > f.array_length) {
      return unexpected("text longer than " + std::to_string(f.array_length) + " characters");
    }
    std::memcpy(p, s.data(), s.size());
    return {};
  }
  if (!v.is_array()) return unexpected(std::string{"expects a list"});
  if (v.size() > f.array_length) return unexpected("more than " + std::to_string(f.array_length) + " elements");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (auto r = put_element(f.type, v[i], p + i * size); !r) return unexpected("element " + std::to_string(i) + " " + r.error());
  }
  return {};
}

template <class T>
expected<std::optional<T>, std::string> optional_number(const Json& header, const char* key) {
  const auto it = header.find(key);
  if (it == header.end() || it->is_null()) return std::optional<T>{};
  if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<std::int64_t>() >= 0)) {
    return unexpected(std::string{"header."} + key + " expects a non-negative integer");
  }
  const auto u = it->get<std::uint64_t>();
  if (u > std::numeric_limits<T>::max()) return unexpected(std::string{"header."} + key + " out of range");
  return std::optional<T>{static_cast<T>(u)};
}

}  // namespace

Json frame_to_json(const Frame& frame, std::optional<std::uint64_t> tlog_time_usec) {
  const MessageInfo* info = find_message(frame.msgid);
  Json out;
  out["name"] = info != nullptr ? std::string{info->name} : "UNKNOWN";
  Json header;
  header["version"] = frame.version;
  header["sysid"] = frame.sysid;
  header["compid"] = frame.compid;
  header["seq"] = frame.seq;
  header["msgid"] = frame.msgid;
  header["len"] = frame.payload_len;
  header["signed"] = frame.is_signed();
  if (frame.signature) {
    header["link_id"] = frame.signature->link_id;
    header["timestamp"] = frame.signature->timestamp;
  }
  if (tlog_time_usec) header["time_usec"] = *tlog_time_usec;
  out["header"] = std::move(header);
  Json fields = Json::object();
  if (info != nullptr) {
    for (const FieldInfo& f : info->fields) {
      const std::uint8_t* p = frame.payload.data() + f.wire_offset;
      if (f.array_length == 0) {
        fields[std::string{f.name}] = element(f.type, p);
      } else if (f.type == FieldType::char_) {
        const auto* end = static_cast<const std::uint8_t*>(std::memchr(p, 0, f.array_length));
        fields[std::string{f.name}] =
            std::string(reinterpret_cast<const char*>(p), end != nullptr ? static_cast<std::size_t>(end - p) : f.array_length);
      } else {
        Json list = Json::array();
        for (std::size_t i = 0; i < f.array_length; ++i) list.push_back(element(f.type, p + i * size_of(f.type)));
        fields[std::string{f.name}] = std::move(list);
      }
    }
  }
  out["fields"] = std::move(fields);
  return out;
}

expected<MessageRequest, std::string> json_to_request(const Json& line) {
  if (!line.is_object()) return unexpected(std::string{"expects a JSON object"});
  const auto name = line.find("name");
  if (name == line.end() || !name->is_string()) return unexpected(std::string{"needs \"name\": the message name"});
  MessageRequest req;
  req.info = find_message(std::string_view{name->get_ref<const std::string&>()});
  if (req.info == nullptr) return unexpected("unknown message " + name->get<std::string>());

  if (const auto h = line.find("header"); h != line.end()) {
    if (!h->is_object()) return unexpected(std::string{"\"header\" must be an object"});
    auto sysid = optional_number<std::uint8_t>(*h, "sysid");
    auto compid = optional_number<std::uint8_t>(*h, "compid");
    auto seq = optional_number<std::uint8_t>(*h, "seq");
    auto version = optional_number<std::uint8_t>(*h, "version");
    auto time = optional_number<std::uint64_t>(*h, "time_usec");
    for (const auto* r : {&sysid, &compid, &seq, &version}) {
      if (!*r) return unexpected(r->error());
    }
    if (!time) return unexpected(time.error());
    req.sysid = *sysid;
    req.compid = *compid;
    req.seq = *seq;
    req.time_usec = *time;
    if (*version) {
      if (**version != 1 && **version != 2) return unexpected(std::string{"header.version must be 1 or 2"});
      req.version = **version;
      if (req.version == 1 && req.info->id > 255) {
        return unexpected(std::string{req.info->name} + " has id > 255: cannot be sent as MAVLink 1");
      }
    }
  }
  if (req.info->id == 0) req.payload[8] = 3;  // HEARTBEAT.mavlink_version: filled by the protocol, as mavgen does
  if (const auto fields = line.find("fields"); fields != line.end()) {
    if (!fields->is_object()) return unexpected(std::string{"\"fields\" must be an object"});
    for (const auto& [key, value] : fields->items()) {
      const FieldInfo* field = nullptr;
      for (const auto& f : req.info->fields) {
        if (f.name == key) field = &f;
      }
      if (field == nullptr) return unexpected(std::string{req.info->name} + " has no field " + key);
      if (auto r = put_field(*field, value, req.payload.data()); !r) {
        return unexpected(std::string{req.info->name} + "." + key + " " + r.error());
      }
    }
  }
  for (const auto& [key, value] : line.items()) {
    if (key != "name" && key != "header" && key != "fields") return unexpected("unknown key \"" + key + "\"");
    (void)value;
  }
  return req;
}

}  // namespace skytrack::protocol::tools
