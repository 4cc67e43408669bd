#pragma once
// The MAVLink parameter protocol's table (reference/mavlink-and-gcs.md 2.6): named, typed, ranged
// values the ground station lists, reads and sets. Values travel C-cast in PARAM_VALUE's float
// (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST, as ArduPilot): integer parameters must be integral and
// small enough to be exact in a float. A set outside the range is refused and the unchanged value is
// sent back, as the protocol asks.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/protocol/messages.hpp>

namespace skytrack::payload {

[[nodiscard]] bool is_integer(protocol::MavParamType t);

struct ParamSpec {
  std::string name;          // ≤ 16 characters, the wire's param_id
  protocol::MavParamType type = protocol::MavParamType::REAL32;
  double min = 0.0;
  double max = 0.0;
  double default_value = 0.0;
  std::string description;   // for --help-params and logs
};

struct ParamValue {
  std::string name;
  float value = 0.0F;
  protocol::MavParamType type = protocol::MavParamType::REAL32;
  std::uint16_t index = 0;
  std::uint16_t count = 0;
};

enum class ParamSetStatus { ok, unknown_name, out_of_range, not_integer, refused };
[[nodiscard]] std::string_view to_string(ParamSetStatus s);

struct ParamSetResult {
  ParamSetStatus status = ParamSetStatus::ok;
  std::optional<ParamValue> current;  // what to broadcast: the new value, or the unchanged one
};

enum class ParamAddError { name_too_long, name_empty, duplicate, bad_range, table_full };
[[nodiscard]] std::string_view to_string(ParamAddError e);

class ParamTable {
 public:
  // Called after a value passed the range checks; returning false refuses it (a component's own
  // cross-field validation). Runs on the caller's thread.
  using Applier = std::function<bool(const std::string& name, double value)>;

  [[nodiscard]] std::optional<ParamAddError> add(ParamSpec spec, Applier apply = {});
  [[nodiscard]] std::uint16_t count() const { return static_cast<std::uint16_t>(entries_.size()); }
  [[nodiscard]] std::optional<ParamValue> by_index(std::size_t index) const;
  // param_id from the wire: up to 16 chars, NUL-padded or not.
  [[nodiscard]] std::optional<ParamValue> by_name(std::string_view name) const;
  [[nodiscard]] std::optional<double> value(std::string_view name) const;
  [[nodiscard]] ParamSetResult set(std::string_view name, float value);
  [[nodiscard]] std::vector<ParamSpec> specs() const;

 private:
  struct Entry {
    ParamSpec spec;
    double value;
    Applier apply;
  };
  [[nodiscard]] ParamValue describe(std::size_t index) const;
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
  std::vector<Entry> entries_;
};

// A param_id field (char[16], NUL-terminated unless exactly 16 long) as a string.
[[nodiscard]] std::string param_id_from_wire(std::string_view raw);

}  // namespace skytrack::payload
