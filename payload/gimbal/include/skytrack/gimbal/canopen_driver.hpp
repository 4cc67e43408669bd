#pragma once
// The `canopen` backend: one CiA 402 drive per axis in profile-position mode (FAULHABER's CANopen
// controllers), on a CanBus passed in. Non-blocking: poll(now) drains received frames, times out
// SDOs and heartbeats, and sends what the state machine needs.
//
// Per drive (axis):
//   Configure ─SDO 0x1017, 0x6060=1, 0x6081/83/84─▶ NMT start ─▶ Enabling ─(statusword → controlword
//   0x06, 0x07, 0x0F)─▶ Operational ─statusword fault / EMCY─▶ Fault ─(0x80 fault reset)─▶ Enabling
//   any ─heartbeat silent > heartbeat_timeout_ms, or N SDO timeouts─▶ Lost ─heartbeat or SDO answer─▶
//   Configure (the drive may have rebooted; so does a boot-up heartbeat)
// Operational, each cycle: new target → SDO 0x607A, controlword 0x3F (new set-point + change
// immediately); statusword bit 12 (set-point acknowledge) → controlword 0x0F; position actual and
// statusword from the TPDO (or SDO reads of 0x6064/0x6041 when tpdo = 0).
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <skytrack/gimbal/can_bus.hpp>
#include <skytrack/gimbal/canopen_protocol.hpp>
#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/drive_axis.hpp>
#include <skytrack/gimbal/driver.hpp>

namespace skytrack::gimbal {

namespace detail {
class TargetTracker;
}

class CanopenDriver final : public GimbalDriver {
 public:
  CanopenDriver(const GimbalConfig& config, std::unique_ptr<CanBus> bus, MonoTime start);
  ~CanopenDriver() override;

  [[nodiscard]] expected<void, DriverError> command(const Setpoint& setpoint) override;
  void poll(MonoTime now) override;
  [[nodiscard]] Attitude attitude() const override;
  [[nodiscard]] Health health() const override;
  [[nodiscard]] const Capabilities& capabilities() const override { return caps_; }

  enum class Phase : std::uint8_t { configure, enabling, operational, fault, lost };
  struct AxisStats {
    Phase phase = Phase::configure;
    std::uint32_t sdo_timeouts = 0;
    std::uint32_t sdo_aborts = 0;
    std::uint32_t emergencies = 0;
    std::uint32_t setpoints_acked = 0;
    std::uint32_t heartbeats = 0;
    std::uint32_t recoveries = 0;
    std::uint32_t pdos = 0;
    std::uint16_t statusword = 0;
    std::int32_t position_counts = 0;
  };
  [[nodiscard]] AxisStats stats(Axis a) const;

 private:
  struct SdoOp {
    canopen::SdoAddress address;
    bool write = false;
    std::uint32_t value = 0;
    int size = 4;
  };
  enum class Handshake : std::uint8_t { idle, await_ack, clearing };
  struct Drive {
    CanopenAxisConfig cfg;
    Phase phase = Phase::configure;
    std::deque<SdoOp> sdo_queue;
    std::optional<SdoOp> sdo_outstanding;
    MonoTime sdo_sent{};
    int consecutive_failures = 0;
    std::string last_failure;
    std::string last_abort;
    std::string fault_reason;
    bool config_queued = false;
    bool heartbeat_armed = false;
    MonoTime heartbeat_deadline{};
    MonoTime next_probe{};
    MonoTime next_fault_reset{};
    MonoTime nmt_start_sent{};
    std::optional<std::uint16_t> statusword;
    std::uint16_t last_controlword = 0;
    detail::MeasuredPosition measured;
    Handshake handshake = Handshake::idle;
    int handshake_cycles = 0;
    std::optional<std::int32_t> sent_counts;
    std::unique_ptr<detail::TargetTracker> tracker;
    AxisStats stats;
  };

  void on_frame(const can_frame& f, MonoTime now);
  void on_sdo_reply(Drive& d, const canopen::SdoReply& r, MonoTime now);
  void on_statusword(Drive& d, std::uint16_t sw, MonoTime now);
  void on_position(Drive& d, std::int32_t counts, MonoTime now);
  void plan(Drive& d, Axis a, MonoTime now);
  void send_sdo(Drive& d, MonoTime now);
  void send(const can_frame& f);
  void write_controlword(Drive& d, std::uint16_t value);
  void become_lost(Drive& d, std::string why, MonoTime now);
  void restart(Drive& d, MonoTime now);
  void on_alive(Drive& d, MonoTime now);
  [[nodiscard]] Drive* drive_for(int node);
  [[nodiscard]] std::string name(const Drive& d) const;
  [[nodiscard]] std::int32_t to_counts(const Drive& d, double rad) const;
  [[nodiscard]] double to_rad(const Drive& d, std::int32_t counts) const;

  CanopenConfig cfg_;
  Capabilities caps_;
  std::unique_ptr<CanBus> bus_;
  std::optional<std::string> bus_error_;
  std::array<Drive, kAxisCount> drives_;
  MonoTime next_cycle_;
};

[[nodiscard]] std::string_view to_string(CanopenDriver::Phase p);

}  // namespace skytrack::gimbal
