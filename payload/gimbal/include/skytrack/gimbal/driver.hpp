#pragma once
// The gimbal driver seam (STYLE.md 1): one narrow interface, one backend per controller family.
// Contract for every backend:
//  - command() only records the target; it never does I/O and never blocks.
//  - poll(now) does the I/O that is ready (non-blocking reads/writes, timeouts against `now`) and
//    returns at once; the payload calls it every frame (or more often).
//  - attitude(), health(), capabilities() are cheap reads of the state the last poll() left.
#include <cstdint>
#include <string_view>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/interface.hpp>

namespace skytrack::gimbal {

enum class DriverError : std::uint8_t {
  lost,              // the controller does not answer / is faulted: the command was refused
  mode_unsupported,  // the backend cannot run that axis in the requested mode
  not_finite,        // NaN or infinite value in the setpoint
};
[[nodiscard]] constexpr std::string_view to_string(DriverError e) {
  switch (e) {
    case DriverError::lost: return "gimbal controller lost";
    case DriverError::mode_unsupported: return "axis mode not supported by this backend";
    case DriverError::not_finite: return "setpoint value is not finite";
  }
  return "?";
}

class GimbalDriver : public Interface {
 public:

  // Records the target; angles outside the axis range are clamped to it by the backend.
  [[nodiscard]] virtual expected<void, DriverError> command(const Setpoint& setpoint) = 0;
  virtual void poll(MonoTime now) = 0;
  [[nodiscard]] virtual Attitude attitude() const = 0;
  [[nodiscard]] virtual Health health() const = 0;
  [[nodiscard]] virtual const Capabilities& capabilities() const = 0;
};

// Shared validation of a setpoint against capabilities (used by every backend's command()).
[[nodiscard]] expected<void, DriverError> check_setpoint(const Setpoint& sp, const Capabilities& caps);

}  // namespace skytrack::gimbal
