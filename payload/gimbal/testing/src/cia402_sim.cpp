#include <skytrack/gimbal/testing/cia402_sim.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace skytrack::gimbal::testing {

using namespace canopen;

Cia402SimDrive::Cia402SimDrive(std::unique_ptr<CanBus> bus, Cia402SimOptions options, MonoTime start)
    : bus_{std::move(bus)}, opt_{options}, position_{static_cast<double>(options.start_counts)}, last_{start},
      next_heartbeat_{start}, next_tpdo_{start} {
  target_ = pending_target_ = options.start_counts;
}

void Cia402SimDrive::send(const can_frame& f) {
  if (!silent_) (void)bus_->send(f);
}

void Cia402SimDrive::reset_application() {
  nmt_ = NmtState::boot_up;
  state_ = DriveState::not_ready;
  controlword_ = 0;
  heartbeat_ms_ = 0;
  mode_ = 0;
  setpoint_ack_ = false;
  target_ = pending_target_ = static_cast<std::int32_t>(std::lround(position_));
  boot_pending_ = true;
}

std::uint16_t Cia402SimDrive::statusword_locked() const {
  std::uint16_t s = encode_state(state_) | sw::kRemote;
  if (state_ == DriveState::ready_to_switch_on || state_ == DriveState::switched_on ||
      state_ == DriveState::operation_enabled || state_ == DriveState::quick_stop_active)
    s |= 1u << 4;  // voltage enabled
  if (std::lround(position_) == target_) s |= sw::kTargetReached;
  if (setpoint_ack_) s |= sw::kSetPointAck;
  return s;
}

void Cia402SimDrive::on_controlword(std::uint16_t cwv) {
  const std::uint16_t prev = controlword_;
  controlword_ = cwv;
  const bool disable_voltage = (cwv & 0x0082) == 0x0000;
  const bool quick_stop = (cwv & 0x0086) == 0x0002;
  const bool shutdown = (cwv & 0x0087) == 0x0006;
  const bool switch_on = (cwv & 0x008F) == 0x0007;
  const bool enable_op = (cwv & 0x008F) == 0x000F;
  switch (state_) {
    case DriveState::switch_on_disabled:
      if (shutdown) state_ = DriveState::ready_to_switch_on;
      break;
    case DriveState::ready_to_switch_on:
      if (switch_on) state_ = DriveState::switched_on;
      else if (enable_op) state_ = DriveState::operation_enabled;
      else if (disable_voltage || quick_stop) state_ = DriveState::switch_on_disabled;
      break;
    case DriveState::switched_on:
      if (enable_op) state_ = DriveState::operation_enabled;
      else if (shutdown) state_ = DriveState::ready_to_switch_on;
      else if (disable_voltage || quick_stop) state_ = DriveState::switch_on_disabled;
      break;
    case DriveState::operation_enabled:
      if (switch_on) state_ = DriveState::switched_on;
      else if (shutdown) state_ = DriveState::ready_to_switch_on;
      else if (disable_voltage) state_ = DriveState::switch_on_disabled;
      else if (quick_stop) state_ = DriveState::quick_stop_active;
      break;
    case DriveState::quick_stop_active:
      if (disable_voltage) state_ = DriveState::switch_on_disabled;
      break;
    case DriveState::fault:
      if ((cwv & cw::kFaultReset) && !(prev & cw::kFaultReset) && !fault_sticky_) {
        state_ = DriveState::switch_on_disabled;
        send(make_emcy(opt_.node, 0x0000, 0x00));  // error reset
      }
      break;
    default: break;
  }
  if (state_ != DriveState::operation_enabled) {
    setpoint_ack_ = false;
    target_ = static_cast<std::int32_t>(std::lround(position_));  // disabled: the motor holds
    return;
  }
  // Profile position: a rising edge of "new set-point" takes the target and raises the ack;
  // the ack falls when the host takes "new set-point" back.
  const bool new_sp = (cwv & cw::kNewSetPoint) != 0;
  const bool new_sp_edge = new_sp && !(prev & cw::kNewSetPoint);
  if (mode_ == kModeProfilePosition && new_sp_edge) {
    const bool relative = (cwv & cw::kRelative) != 0;
    target_ = relative ? target_ + pending_target_ : pending_target_;
    setpoint_ack_ = true;
    ++setpoints_;
  }
  if (!new_sp) setpoint_ack_ = false;
}

void Cia402SimDrive::on_sdo(const SdoRequest& r) {
  ++sdo_requests_;
  const SdoAddress a = r.address;
  const bool up = r.kind == SdoRequestKind::upload;
  auto reply = [&](std::uint32_t v, int size) { send(make_sdo_upload_reply(opt_.node, a, v, size)); };
  auto abort = [&](SdoAbort code) { send(make_sdo_abort(opt_.node, a, static_cast<std::uint32_t>(code))); };
  auto ack = [&] { send(make_sdo_download_ack(opt_.node, a)); };
  auto size_ok = [&](int want) { return r.size_bytes == 0 || r.size_bytes == want; };
  if (a.subindex != 0) return abort(SdoAbort::no_subindex);
  switch (a.index) {
    case kDeviceType:
      if (!up) return abort(SdoAbort::read_only);
      return reply(0x00420192, 4);  // CiA 402 drive, servo
    case kProducerHeartbeat:
      if (up) return reply(heartbeat_ms_, 2);
      if (!size_ok(2)) return abort(SdoAbort::bad_length);
      heartbeat_ms_ = static_cast<std::uint16_t>(r.value);
      return ack();
    case kControlword:
      if (up) return reply(controlword_, 2);
      if (!size_ok(2)) return abort(SdoAbort::bad_length);
      ack();
      return on_controlword(static_cast<std::uint16_t>(r.value));
    case kStatusword:
      if (!up) return abort(SdoAbort::read_only);
      return reply(statusword_locked(), 2);
    case kModesOfOperation:
      if (up) return reply(static_cast<std::uint8_t>(mode_), 1);
      if (!size_ok(1)) return abort(SdoAbort::bad_length);
      if (r.value != 1 && r.value != 3) return abort(SdoAbort::value_range);
      mode_ = static_cast<std::int8_t>(r.value);
      return ack();
    case kModesDisplay:
      if (!up) return abort(SdoAbort::read_only);
      return reply(static_cast<std::uint8_t>(mode_), 1);
    case kPositionActual:
      if (!up) return abort(SdoAbort::read_only);
      return reply(static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(position_))), 4);
    case kTargetPosition:
      if (up) return reply(static_cast<std::uint32_t>(pending_target_), 4);
      if (!size_ok(4)) return abort(SdoAbort::bad_length);
      pending_target_ = static_cast<std::int32_t>(r.value);
      return ack();
    case kProfileVelocity:
    case kProfileAccel:
    case kProfileDecel: {
      std::uint32_t& v = a.index == kProfileVelocity ? profile_velocity_ : (a.index == kProfileAccel ? profile_accel_ : profile_decel_);
      if (up) return reply(v, 4);
      if (!size_ok(4)) return abort(SdoAbort::bad_length);
      if (r.value == 0) return abort(SdoAbort::value_range);
      v = r.value;
      return ack();
    }
    default: return abort(SdoAbort::no_object);
  }
}

void Cia402SimDrive::on_frame(const can_frame& f) {
  if (const auto nmt = parse_nmt(f)) {
    if (nmt->node != 0 && nmt->node != opt_.node) return;
    switch (nmt->command) {
      case NmtCommand::start: nmt_ = NmtState::operational; break;
      case NmtCommand::stop: nmt_ = NmtState::stopped; break;
      case NmtCommand::pre_operational: nmt_ = NmtState::pre_operational; break;
      case NmtCommand::reset_node:
      case NmtCommand::reset_communication: reset_application(); break;
    }
    return;
  }
  if ((f.can_id & CAN_SFF_MASK) == kCobSdoRx + static_cast<std::uint32_t>(opt_.node)) {
    if (nmt_ == NmtState::stopped || nmt_ == NmtState::boot_up) return;
    const auto r = parse_sdo_request(f);
    if (!r) {
      send(make_sdo_abort(opt_.node, {}, static_cast<std::uint32_t>(SdoAbort::bad_command)));
      return;
    }
    on_sdo(*r);
  }
}

void Cia402SimDrive::step(MonoTime now) {
  std::lock_guard lock{mutex_};
  for (int i = 0; i < 256; ++i) {
    auto r = bus_->receive();
    if (!r || !*r) break;
    if (!silent_) on_frame(**r);
  }
  if (boot_pending_) {
    send(make_heartbeat(opt_.node, NmtState::boot_up));
    nmt_ = NmtState::pre_operational;
    state_ = DriveState::switch_on_disabled;  // initialisation done
    boot_pending_ = false;
    next_heartbeat_ = now;
  }
  const double dt = std::clamp(seconds_between(last_, now), 0.0, 1.0);
  last_ = now;
  if (state_ == DriveState::operation_enabled) {
    const double v = std::min<double>(profile_velocity_, opt_.max_velocity_cps);
    const double err = target_ - position_;
    position_ += std::clamp(err, -v * dt, v * dt);
  }
  if (heartbeat_ms_ > 0 && now >= next_heartbeat_) {
    send(make_heartbeat(opt_.node, nmt_));
    next_heartbeat_ = now + std::chrono::milliseconds{heartbeat_ms_};
  }
  if (opt_.tpdo > 0 && nmt_ == NmtState::operational && now >= next_tpdo_) {
    send(make_status_position_pdo(tpdo_cob(opt_.tpdo, opt_.node),
                                  {statusword_locked(), static_cast<std::int32_t>(std::lround(position_))}));
    next_tpdo_ = now + std::chrono::milliseconds{opt_.tpdo_period_ms};
  }
}

void Cia402SimDrive::inject_fault(std::uint16_t emcy_code) {
  std::lock_guard lock{mutex_};
  state_ = DriveState::fault;
  setpoint_ack_ = false;
  target_ = static_cast<std::int32_t>(std::lround(position_));
  send(make_emcy(opt_.node, emcy_code, 0x01));
}

void Cia402SimDrive::set_fault_sticky(bool sticky) {
  std::lock_guard lock{mutex_};
  fault_sticky_ = sticky;
}

void Cia402SimDrive::set_silent(bool silent) {
  std::lock_guard lock{mutex_};
  silent_ = silent;
}

void Cia402SimDrive::reboot() {
  std::lock_guard lock{mutex_};
  reset_application();
}

std::int32_t Cia402SimDrive::position_counts() const {
  std::lock_guard lock{mutex_};
  return static_cast<std::int32_t>(std::lround(position_));
}
std::int32_t Cia402SimDrive::target_counts() const {
  std::lock_guard lock{mutex_};
  return target_;
}
DriveState Cia402SimDrive::state() const {
  std::lock_guard lock{mutex_};
  return state_;
}
NmtState Cia402SimDrive::nmt() const {
  std::lock_guard lock{mutex_};
  return nmt_;
}
std::uint16_t Cia402SimDrive::statusword() const {
  std::lock_guard lock{mutex_};
  return statusword_locked();
}
std::uint32_t Cia402SimDrive::setpoints_accepted() const {
  std::lock_guard lock{mutex_};
  return setpoints_;
}
std::uint32_t Cia402SimDrive::sdo_requests() const {
  std::lock_guard lock{mutex_};
  return sdo_requests_;
}

}  // namespace skytrack::gimbal::testing
