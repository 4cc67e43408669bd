#include <skytrack/gimbal/config.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include <skytrack/shared/serial.hpp>

namespace skytrack::gimbal {

std::string_view to_string(Backend b) { return name_of(kBackendNames, b); }

std::optional<Backend> parse_backend(std::string_view name) { return value_of(kBackendNames, name); }

namespace {

class Checker {
 public:
  explicit Checker(FieldErrors& out) : out_{out} {}
  void fail(std::string field, std::string message) { out_.push_back({std::move(field), std::move(message)}); }
  void finite_positive(const std::string& field, double v) {
    if (!std::isfinite(v) || v <= 0.0) fail(field, "must be a positive number, got " + num(v));
  }
  void finite_non_negative(const std::string& field, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(field, "must be zero or positive, got " + num(v));
  }
  void int_range(const std::string& field, long long v, long long lo, long long hi) {
    check_range(out_, field, static_cast<double>(v), static_cast<double>(lo), static_cast<double>(hi));
  }
  static std::string num(double v) { return std::isfinite(v) ? std::to_string(v) : "a non-finite value"; }

 private:
  FieldErrors& out_;
};

void check_axis(Checker& c, const std::string& name, const AxisLimits& a) {
  if (!std::isfinite(a.min_rad) || !std::isfinite(a.max_rad) || a.min_rad >= a.max_rad)
    c.fail(name + ".min_rad", "must be finite and below " + name + ".max_rad");
  else if (a.min_rad < -2.0 * std::numbers::pi || a.max_rad > 2.0 * std::numbers::pi)
    c.fail(name + (a.min_rad < -2.0 * std::numbers::pi ? ".min_rad" : ".max_rad"), "must lie within ±2π");
  c.finite_positive(name + ".max_rate_rads", a.max_rate_rads);
  c.finite_positive(name + ".max_accel_rads2", a.max_accel_rads2);
}

void check_faulhaber(Checker& c, const FaulhaberConfig& f) {
  if (f.device.empty()) c.fail("faulhaber.device", "must name the serial device, e.g. /dev/ttyS1");
  if (f.baud <= 0 || !link::is_supported_baud(static_cast<std::uint32_t>(f.baud)))
    c.fail("faulhaber.baud", "must be a rate termios can set (9600, 19200, …, 115200), got " + std::to_string(f.baud));
  c.int_range("faulhaber.pan.node", f.pan.node, 0, 255);
  c.int_range("faulhaber.tilt.node", f.tilt.node, 0, 255);
  if (f.pan.node == f.tilt.node) c.fail("faulhaber.tilt.node", "must differ from faulhaber.pan.node (both " + std::to_string(f.pan.node) + ")");
  else if (f.pan.node == 0 || f.tilt.node == 0)
    c.fail(f.pan.node == 0 ? "faulhaber.pan.node" : "faulhaber.tilt.node", "node 0 addresses every drive; give each axis its own node 1…255");
  c.int_range("faulhaber.reply_timeout_ms", f.reply_timeout_ms, 1, 10000);
  c.int_range("faulhaber.lost_after_timeouts", f.lost_after_timeouts, 1, 1000);
  c.int_range("faulhaber.cycle_ms", f.cycle_ms, 1, 10000);
  c.int_range("faulhaber.retry_ms", f.retry_ms, 1, 60000);
  c.int_range("faulhaber.status_every", f.status_every, 1, 100000);
}

void check_canopen(Checker& c, const CanopenConfig& o) {
  if (o.interface.empty() || o.interface.size() >= 16) c.fail("canopen.interface", "must name a CAN interface (1…15 characters), e.g. can0");
  c.int_range("canopen.pan.node", o.pan.node, 1, 127);
  c.int_range("canopen.tilt.node", o.tilt.node, 1, 127);
  if (o.pan.node == o.tilt.node) c.fail("canopen.tilt.node", "must differ from canopen.pan.node (both " + std::to_string(o.pan.node) + ")");
  c.int_range("canopen.sdo_timeout_ms", o.sdo_timeout_ms, 1, 10000);
  c.int_range("canopen.lost_after_timeouts", o.lost_after_timeouts, 1, 1000);
  c.int_range("canopen.heartbeat_period_ms", o.heartbeat_period_ms, 1, 65535);
  if (o.heartbeat_timeout_ms <= o.heartbeat_period_ms)
    c.fail("canopen.heartbeat_timeout_ms", "must be longer than canopen.heartbeat_period_ms (" + std::to_string(o.heartbeat_period_ms) + ")");
  c.int_range("canopen.tpdo", o.tpdo, 0, 4);
  c.int_range("canopen.cycle_ms", o.cycle_ms, 1, 10000);
  if (o.profile_velocity_cps == 0) c.fail("canopen.profile_velocity_cps", "must be positive");
  if (o.profile_accel_cps2 == 0) c.fail("canopen.profile_accel_cps2", "must be positive");
}

}  // namespace

FieldErrors GimbalConfig::validate() const {
  FieldErrors out;
  Checker c{out};
  if (!std::isfinite(encoder_rad_per_count) || encoder_rad_per_count <= 0.0 || encoder_rad_per_count > 0.1)
    c.fail("encoder_rad_per_count", "must be in (0, 0.1] rad per count, got " + Checker::num(encoder_rad_per_count));
  check_axis(c, "pan", pan);
  check_axis(c, "tilt", tilt);
  switch (backend) {
    case Backend::sim:
      c.finite_non_negative("sim.command_delay_s", sim.command_delay_s);
      c.finite_non_negative("sim.measurement_delay_s", sim.measurement_delay_s);
      if (sim.command_delay_s > 1.0) c.fail("sim.command_delay_s", "must be at most 1 s");
      if (sim.measurement_delay_s > 1.0) c.fail("sim.measurement_delay_s", "must be at most 1 s");
      if (!std::isfinite(sim.initial_pan_rad) || sim.initial_pan_rad < pan.min_rad || sim.initial_pan_rad > pan.max_rad)
        c.fail("sim.initial_pan_rad", "must lie within pan.min_rad…pan.max_rad");
      if (!std::isfinite(sim.initial_tilt_rad) || sim.initial_tilt_rad < tilt.min_rad || sim.initial_tilt_rad > tilt.max_rad)
        c.fail("sim.initial_tilt_rad", "must lie within tilt.min_rad…tilt.max_rad");
      break;
    case Backend::faulhaber_serial: check_faulhaber(c, faulhaber); break;
    case Backend::canopen: check_canopen(c, canopen); break;
  }
  return out;
}

}  // namespace skytrack::gimbal
