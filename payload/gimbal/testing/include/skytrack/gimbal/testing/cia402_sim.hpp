#pragma once
// A simulated CiA 402 drive for functional tests, on any CanBus (the in-process bus or a SocketCAN
// socket on vcan0): NMT slave with boot-up message and heartbeat producer (0x1017), an SDO server
// for the objects the backend uses (aborts for the rest), the power drive state machine driven by
// the controlword, profile position with the new set-point / set-point acknowledge handshake, a
// motor moving toward the target at the profile velocity, a TPDO with statusword + position actual
// in Operational, EMCY on faults. It can be told to fault or to go silent. Stepped with injected
// time; thread-safe.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include <skytrack/gimbal/can_bus.hpp>
#include <skytrack/gimbal/canopen_protocol.hpp>
#include <skytrack/shared/clock.hpp>

namespace skytrack::gimbal::testing {

struct Cia402SimOptions {
  int node = 1;
  int tpdo = 2;                  // TPDO number carrying statusword + position (0 = none)
  int tpdo_period_ms = 10;
  std::int32_t start_counts = 0;
  double max_velocity_cps = 1e6;  // the motor's own limit over the profile velocity
};

class Cia402SimDrive {
 public:
  Cia402SimDrive(std::unique_ptr<CanBus> bus, Cia402SimOptions options, MonoTime start);
  void step(MonoTime now);

  void inject_fault(std::uint16_t emcy_code);   // → Fault, EMCY sent
  void set_fault_sticky(bool sticky);           // while set, fault reset does not clear it
  void set_silent(bool silent);                 // sends nothing, ignores everything
  void reboot();                                // power cycle: boot-up message, configuration lost

  [[nodiscard]] std::int32_t position_counts() const;
  [[nodiscard]] std::int32_t target_counts() const;
  [[nodiscard]] canopen::DriveState state() const;
  [[nodiscard]] canopen::NmtState nmt() const;
  [[nodiscard]] std::uint16_t statusword() const;
  [[nodiscard]] std::uint32_t setpoints_accepted() const;
  [[nodiscard]] std::uint32_t sdo_requests() const;

 private:
  void on_frame(const can_frame& f);
  void on_sdo(const canopen::SdoRequest& r);
  void on_controlword(std::uint16_t cw);
  void send(const can_frame& f);
  void reset_application();
  [[nodiscard]] std::uint16_t statusword_locked() const;

  mutable std::mutex mutex_;
  std::unique_ptr<CanBus> bus_;
  Cia402SimOptions opt_;
  canopen::NmtState nmt_ = canopen::NmtState::boot_up;
  canopen::DriveState state_ = canopen::DriveState::not_ready;
  bool boot_pending_ = true;
  bool silent_ = false;
  bool fault_sticky_ = false;
  std::uint16_t controlword_ = 0;
  std::uint16_t heartbeat_ms_ = 0;
  std::int8_t mode_ = 0;
  std::int32_t target_ = 0;
  std::int32_t pending_target_ = 0;  // 0x607A as written; taken on the new set-point edge
  double position_ = 0.0;
  std::uint32_t profile_velocity_ = 1000;
  std::uint32_t profile_accel_ = 10000;
  std::uint32_t profile_decel_ = 10000;
  bool setpoint_ack_ = false;
  std::uint32_t setpoints_ = 0;
  std::uint32_t sdo_requests_ = 0;
  MonoTime last_;
  MonoTime next_heartbeat_;
  MonoTime next_tpdo_;
};

}  // namespace skytrack::gimbal::testing
