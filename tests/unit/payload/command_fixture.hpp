#pragma once
// What the CommandTable tests (test_commands.cpp, test_command_coverage.cpp) share: the generated command
// enums, message ids as REQUEST_MESSAGE / SET_MESSAGE_INTERVAL carry them (a float param), and a COMMAND_LONG
// from the ground station (255/190) to our system 1.
#include <array>
#include <chrono>
#include <cstdint>
#include <utility>

#include <skytrack/payload/commands.hpp>

namespace skytrack::payload::command_test {

using protocol::MavCmd;
using protocol::MavResult;
namespace msg = protocol::msg;

inline const MonoTime t0{std::chrono::seconds{50}};

constexpr float id_param(std::uint32_t id) { return static_cast<float>(id); }

inline CommandLong cmd(MavCmd c, std::array<float, 7> p = {}, std::uint8_t target_component = 100) {
  CommandLong x;
  x.command = static_cast<std::uint16_t>(c);
  x.param = p;
  x.target_system = 1;
  x.target_component = target_component;
  x.source_system = 255;
  x.source_component = std::to_underlying(protocol::MavComponent::MISSIONPLANNER);
  return x;
}

}  // namespace skytrack::payload::command_test
