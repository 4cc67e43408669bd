#pragma once
// COMMAND_LONG's seven parameters as one array (MAVLink names them param1…param7).
#include <array>
#include <cstdint>

#include <skytrack/protocol/messages.hpp>

namespace skytrack::protocol {

using CommandParams = std::array<float, 7>;

[[nodiscard]] inline msg::CommandLong make_command_long(std::uint8_t target_system, std::uint8_t target_component,
                                                        std::uint16_t command, const CommandParams& p) {
  msg::CommandLong c{};
  c.target_system = target_system;
  c.target_component = target_component;
  c.command = command;
  c.param1 = p[0];
  c.param2 = p[1];
  c.param3 = p[2];
  c.param4 = p[3];
  c.param5 = p[4];
  c.param6 = p[5];
  c.param7 = p[6];
  return c;
}

[[nodiscard]] inline CommandParams params_of(const msg::CommandLong& c) {
  return {c.param1, c.param2, c.param3, c.param4, c.param5, c.param6, c.param7};
}

}  // namespace skytrack::protocol
