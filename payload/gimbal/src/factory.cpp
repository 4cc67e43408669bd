#include <skytrack/gimbal/factory.hpp>

#include <skytrack/gimbal/can_bus.hpp>
#include <skytrack/gimbal/canopen_driver.hpp>
#include <skytrack/gimbal/faulhaber_driver.hpp>
#include <skytrack/gimbal/sim_gimbal.hpp>
#include <skytrack/shared/serial.hpp>

namespace skytrack::gimbal {

expected<std::unique_ptr<GimbalDriver>, FactoryError> make_driver(const GimbalConfig& config, MonoTime now) {
  if (const auto bad = config.validate(); !bad.empty()) {
    FieldErrors named;
    append_prefixed(named, "gimbal", bad);
    return unexpected(FactoryError{to_string(named)});
  }
  switch (config.backend) {
    case Backend::sim: return std::unique_ptr<GimbalDriver>{std::make_unique<SimGimbal>(config, now)};
    case Backend::faulhaber_serial: {
      // validate() has bounded the rate to one termios can set.
      auto port = link::open_serial(config.faulhaber.device, static_cast<std::uint32_t>(config.faulhaber.baud));
      if (!port) return unexpected(FactoryError{"gimbal faulhaber-serial: " + port.error().message()});
      return std::unique_ptr<GimbalDriver>{std::make_unique<FaulhaberDriver>(config, std::move(*port), now)};
    }
    case Backend::canopen: {
      auto bus = open_socketcan(config.canopen.interface);
      if (!bus) return unexpected(FactoryError{"gimbal canopen: " + bus.error().what});
      return std::unique_ptr<GimbalDriver>{std::make_unique<CanopenDriver>(config, std::move(*bus), now)};
    }
  }
  return unexpected(FactoryError{"gimbal.backend: unknown backend"});
}

}  // namespace skytrack::gimbal
