#pragma once
// Frames <-> the JSON lines of `skytrack-mav dump` / `encode`:
//   {"name":"HEARTBEAT","header":{"version":2,"sysid":1,"compid":154,"seq":0,"msgid":0,"signed":false},
//    "fields":{"type":26,"autopilot":8,...}}
// Fields appear under their XML names in XML order; char[N] as a string, other arrays as lists, NaN as null.
// The header may also carry link_id and timestamp (signed frames) and time_usec (tlog records).
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/registry.hpp>
#include <skytrack/shared/expected.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace skytrack::protocol::tools {

using Json = nlohmann::ordered_json;

[[nodiscard]] Json frame_to_json(const Frame& frame, std::optional<std::uint64_t> tlog_time_usec = std::nullopt);

// What an input line asks to send.
struct MessageRequest {
  const MessageInfo* info = nullptr;
  std::array<std::uint8_t, 255> payload{};  // full (untruncated) payload
  std::optional<std::uint8_t> sysid;
  std::optional<std::uint8_t> compid;
  std::optional<std::uint8_t> seq;
  std::uint8_t version = 2;
  std::optional<std::uint64_t> time_usec;
};

// A clear message (without the line number, which the caller adds) when the JSON does not describe a
// message of the dialect.
[[nodiscard]] expected<MessageRequest, std::string> json_to_request(const Json& line);

}  // namespace skytrack::protocol::tools
