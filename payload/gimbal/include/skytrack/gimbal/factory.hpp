#pragma once
// The one place a backend is chosen from the configuration (STYLE.md 1, like ArduPilot's
// AP_Mount::init switch). It validates the config, opens the backend's transport (serial device
// or SocketCAN interface) and passes it in.
#include <memory>
#include <string>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/driver.hpp>
#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal {

struct FactoryError {
  std::string message;  // "gimbal.faulhaber.baud: …" or "open /dev/ttyS1: No such file or directory"
};

[[nodiscard]] expected<std::unique_ptr<GimbalDriver>, FactoryError> make_driver(const GimbalConfig& config, MonoTime now);

}  // namespace skytrack::gimbal
