#pragma once
// Messages the tests send again and again, built from the generated enums (header-only: include it only
// from tests that link skytrack::protocol).
#include <cstdint>
#include <utility>

#include <skytrack/protocol/messages.hpp>

namespace skytrack::test {

// The ground station's address as the payload sees it: skytrack-gcs's defaults (gcs/client config.hpp),
// system 255 and MAV_COMP_ID_MISSIONPLANNER.
inline constexpr std::uint8_t kGcsSystem = 255;
inline constexpr std::uint8_t kGcsComponent = std::to_underlying(protocol::MavComponent::MISSIONPLANNER);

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

// The operator's selection of a box (camera pixels, cut to whole pixels) on frame `frame_id`, as the
// payload's camera (system 1) sees frames of frame_w x frame_h.
inline protocol::msg::SkytrackTrackSelection selection(std::uint16_t request_id, std::uint32_t frame_id, double x,
                                                       double y, double width, double height,
                                                       std::uint16_t frame_w = 640, std::uint16_t frame_h = 480) {
  const auto px = [](double v) { return static_cast<std::uint16_t>(v < 0 ? 0 : v); };
  return {.target_system = 1, .target_component = std::to_underlying(protocol::MavComponent::CAMERA),
          .request_id = request_id, .frame_id = frame_id, .x = px(x), .y = px(y), .width = px(width),
          .height = px(height), .frame_width = frame_w, .frame_height = frame_h};
}

}  // namespace skytrack::test
