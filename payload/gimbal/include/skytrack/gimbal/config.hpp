#pragma once
// Typed configuration of the gimbal driver (STYLE.md 8). The YAML loader fills GimbalConfig; the
// backend is chosen from it in one place (factory.hpp). validate() names every bad field by its path
// inside the gimbal section (e.g. "faulhaber.tilt.node"); whoever holds the section prefixes it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/shared/enum_names.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/validation.hpp>

namespace skytrack::gimbal {

enum class Backend : std::uint8_t { sim, faulhaber_serial, canopen };
inline constexpr EnumNames<Backend, 3> kBackendNames{
    {{"sim", Backend::sim}, {"faulhaber-serial", Backend::faulhaber_serial}, {"canopen", Backend::canopen}}};
[[nodiscard]] std::string_view to_string(Backend b);
[[nodiscard]] std::optional<Backend> parse_backend(std::string_view name);  // "sim" | "faulhaber-serial" | "canopen"

struct SimConfig {
  double command_delay_s = 0.02;      // from command() to the motors acting on it
  double measurement_delay_s = 0.01;  // age of the attitude the sim reports
  double initial_pan_rad = 0.0;
  double initial_tilt_rad = 0.0;
};

// One position-controlled drive per axis: a FAULHABER controller on the RS232 line (node number,
// NODEADR 1…255) or a CiA 402 drive on the CAN bus (node id 1…127).
struct DriveAxisConfig {
  int node = 1;
  bool invert = false;          // positive counts turn the axis the negative way
  std::int32_t zero_count = 0;  // counts at the axis' mechanical zero
};
using FaulhaberAxisConfig = DriveAxisConfig;
using CanopenAxisConfig = DriveAxisConfig;

struct FaulhaberConfig {
  std::string device = "/dev/ttyS1";
  int baud = 115200;
  FaulhaberAxisConfig pan{1, false, 0};
  FaulhaberAxisConfig tilt{2, false, 0};
  int reply_timeout_ms = 50;     // the answers to one batch of requests must arrive within this
  int lost_after_timeouts = 3;   // consecutive failed requests/batches before a controller is lost
  int cycle_ms = 20;             // how often targets are sent and positions read
  int retry_ms = 500;            // how often a lost controller is probed
  int status_every = 10;         // read GST/GFS every N cycles
};

// CiA 402 drive per axis on one CAN bus, told apart by node id (1…127).
struct CanopenConfig {
  std::string interface = "can0";
  CanopenAxisConfig pan{1, false, 0};
  CanopenAxisConfig tilt{2, false, 0};
  int sdo_timeout_ms = 100;
  int lost_after_timeouts = 3;
  int heartbeat_period_ms = 100;   // written to the drive's 0x1017 producer heartbeat time
  int heartbeat_timeout_ms = 350;  // consumer: silence longer than this means lost
  int tpdo = 2;                    // TPDO carrying statusword + position actual (1…4); 0 = poll by SDO
  int cycle_ms = 20;               // how often a new target set-point is sent
  std::uint32_t profile_velocity_cps = 20000;  // 0x6081, counts/s
  std::uint32_t profile_accel_cps2 = 100000;   // 0x6083/0x6084, counts/s²
};

struct GimbalConfig {
  Backend backend = Backend::sim;
  double encoder_rad_per_count = 1e-4;  // 100 µrad per count (paper III.B)
  AxisLimits pan{-3.0, 3.0, 2.0, 10.0};
  AxisLimits tilt{-1.5, 0.5, 2.0, 10.0};
  SimConfig sim;
  FaulhaberConfig faulhaber;
  CanopenConfig canopen;
  [[nodiscard]] const AxisLimits& limits(Axis a) const { return a == Axis::pan ? pan : tilt; }
  // Every bad field; only the settings of the chosen backend are checked (an unused backend's may be anything).
  [[nodiscard]] FieldErrors validate() const;
};


}  // namespace skytrack::gimbal
