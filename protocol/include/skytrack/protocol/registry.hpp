#pragma once
// The dialect at run time: what generic tools (skytrack-mav dump/encode, the framing code) need to know
// about every message without its C++ type. Generated from protocol/dialect/skytrack.xml into
// dialect_table.cpp; constant data, not state.
#include <cstdint>
#include <span>
#include <string_view>

namespace skytrack::protocol {

enum class FieldType : std::uint8_t { uint8, int8, uint16, int16, uint32, int32, uint64, int64, float32, float64, char_ };

[[nodiscard]] constexpr std::size_t size_of(FieldType t) {
  switch (t) {
    case FieldType::uint8:
    case FieldType::int8:
    case FieldType::char_: return 1;
    case FieldType::uint16:
    case FieldType::int16: return 2;
    case FieldType::uint32:
    case FieldType::int32:
    case FieldType::float32: return 4;
    case FieldType::uint64:
    case FieldType::int64:
    case FieldType::float64: return 8;
  }
  return 0;
}

[[nodiscard]] constexpr std::string_view to_string(FieldType t) {
  switch (t) {
    case FieldType::uint8: return "uint8_t";
    case FieldType::int8: return "int8_t";
    case FieldType::uint16: return "uint16_t";
    case FieldType::int16: return "int16_t";
    case FieldType::uint32: return "uint32_t";
    case FieldType::int32: return "int32_t";
    case FieldType::uint64: return "uint64_t";
    case FieldType::int64: return "int64_t";
    case FieldType::float32: return "float";
    case FieldType::float64: return "double";
    case FieldType::char_: return "char";
  }
  return "unknown";
}

struct FieldInfo {
  std::string_view name;        // as in the XML
  FieldType type;               // element type
  std::uint16_t array_length;   // 0 = scalar
  std::uint16_t wire_offset;    // byte offset in the (untruncated) payload
  bool extension;               // declared after <extensions/>
  std::string_view enum_name;   // XML enum the value belongs to, or empty
  std::string_view units;       // XML units, or empty
};

struct MessageInfo {
  std::uint32_t id;
  std::string_view name;
  std::uint8_t crc_extra;
  std::uint8_t min_len;                  // payload bytes without extensions
  std::uint8_t max_len;                  // payload bytes with extensions
  std::span<const FieldInfo> fields;     // in XML order
};

// Every message of the dialect, ordered by id.
[[nodiscard]] std::span<const MessageInfo> all_messages();
// nullptr when the id / name is not in the dialect.
[[nodiscard]] const MessageInfo* find_message(std::uint32_t id);
[[nodiscard]] const MessageInfo* find_message(std::string_view name);

}  // namespace skytrack::protocol
