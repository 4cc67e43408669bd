#pragma once
// Whether a message's target fields name us. One rule for every handler: the target system is ours or 0
// (broadcast), the target component is 0 (every component) or one the message is for — the camera for
// parameters, selections and templates; the camera or the gimbal for commands and gimbal setpoints (the
// camera carries the gimbal, and a gimbal manager is addressed through either).
#include <cstdint>

#include <skytrack/payload/commands.hpp>

namespace skytrack::payload {

enum class Addressee : std::uint8_t { camera, camera_or_gimbal };

[[nodiscard]] constexpr bool for_our_system(std::uint8_t target_system, const Identity& id) {
  return target_system == 0 || target_system == id.system_id;
}

[[nodiscard]] constexpr bool addressed_to_us(std::uint8_t target_system, std::uint8_t target_component,
                                             const Identity& id, Addressee who) {
  if (!for_our_system(target_system, id)) return false;
  if (target_component == 0 || target_component == id.camera_component) return true;
  return who == Addressee::camera_or_gimbal && target_component == id.gimbal_component;
}

}  // namespace skytrack::payload
