#pragma once
// Messages the tests send again and again, built from the generated enums (header-only: include it only
// from tests that link skytrack::protocol).
#include <cstdint>
#include <utility>

#include <skytrack/protocol/messages.hpp>

namespace skytrack::test {

// A ground station's heartbeat: MAV_TYPE_GCS, no autopilot.
inline protocol::msg::Heartbeat gcs_heartbeat() {
  protocol::msg::Heartbeat hb{};
  hb.type = std::to_underlying(protocol::MavType::GCS);
  hb.autopilot = std::to_underlying(protocol::MavAutopilot::INVALID);
  return hb;
}

// The gimbal device's heartbeat (the reference's test vector: MAV_TYPE_GIMBAL, ACTIVE).
inline protocol::msg::Heartbeat gimbal_heartbeat() {
  protocol::msg::Heartbeat hb{};
  hb.type = std::to_underlying(protocol::MavType::GIMBAL);
  hb.autopilot = std::to_underlying(protocol::MavAutopilot::INVALID);
  hb.system_status = std::to_underlying(protocol::MavState::ACTIVE);
  return hb;
}

// A COMMAND_LONG to one of the payload's components (system 1), parameters zero.
inline protocol::msg::CommandLong command_to(protocol::MavComponent component, protocol::MavCmd command) {
  protocol::msg::CommandLong c{};
  c.target_system = 1;
  c.target_component = std::to_underlying(component);
  c.command = std::to_underlying(command);
  return c;
}

}  // namespace skytrack::test
