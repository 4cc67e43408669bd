#pragma once
// COMMAND_INT carries the same MAV_CMDs as COMMAND_LONG (reference 2.2): params 1-4 as floats, 5 and 6 as
// int32 x/y (degE7 for positions), 7 as float z, and a frame. None of the commands the payload handles takes a
// position, so each arrives as the COMMAND_LONG it equals (x, y as plain numbers; no confirmation counter, so a
// resent COMMAND_INT is executed again, as the protocol has it).
#include <skytrack/payload/commands.hpp>
#include <skytrack/protocol/messages.hpp>

namespace skytrack::payload {

[[nodiscard]] inline CommandLong to_command_long(const protocol::msg::CommandInt& m, std::uint8_t source_system,
                                                 std::uint8_t source_component) {
  CommandLong c;
  c.command = m.command;
  c.param = {m.param1, m.param2, m.param3, m.param4, static_cast<float>(m.x), static_cast<float>(m.y), m.z};
  c.target_system = m.target_system;
  c.target_component = m.target_component;
  c.confirmation = 0;
  c.source_system = source_system;
  c.source_component = source_component;
  return c;
}

[[nodiscard]] inline CommandLong to_command_long(const protocol::msg::CommandLong& m, std::uint8_t source_system,
                                                 std::uint8_t source_component) {
  CommandLong c;
  c.command = m.command;
  c.param = {m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7};
  c.target_system = m.target_system;
  c.target_component = m.target_component;
  c.confirmation = m.confirmation;
  c.source_system = source_system;
  c.source_component = source_component;
  return c;
}

}  // namespace skytrack::payload
