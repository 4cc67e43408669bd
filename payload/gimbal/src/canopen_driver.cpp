#include <skytrack/gimbal/canopen_driver.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "target_tracker.hpp"

namespace skytrack::gimbal {

using namespace canopen;

namespace {
std::chrono::milliseconds ms(int v) { return std::chrono::milliseconds{v}; }
constexpr int kProbeMs = 500;        // how often a lost drive is asked for its statusword
constexpr int kFaultResetMs = 500;   // how often a faulted drive is sent a fault reset
constexpr int kAckWaitCycles = 5;    // cycles to wait for the set-point ack on the TPDO before asking
constexpr std::uint16_t kSetPointCmd = cw::kEnableOperationCmd | cw::kNewSetPoint | cw::kChangeImmediately;
}  // namespace

std::string_view to_string(CanopenDriver::Phase p) {
  switch (p) {
    case CanopenDriver::Phase::configure: return "configuring";
    case CanopenDriver::Phase::enabling: return "enabling";
    case CanopenDriver::Phase::operational: return "operational";
    case CanopenDriver::Phase::fault: return "fault";
    case CanopenDriver::Phase::lost: return "lost";
  }
  return "?";
}

CanopenDriver::CanopenDriver(const GimbalConfig& config, std::unique_ptr<CanBus> bus, MonoTime start)
    : cfg_{config.canopen}, caps_{detail::capabilities_of(config, "canopen")}, bus_{std::move(bus)}, next_cycle_{start} {
  drives_[index(Axis::pan)].cfg = cfg_.pan;
  drives_[index(Axis::tilt)].cfg = cfg_.tilt;
  for (auto& d : drives_) {
    d.tracker = std::make_unique<detail::TargetTracker>();
    d.next_probe = start;
  }
}

CanopenDriver::~CanopenDriver() = default;

std::string CanopenDriver::name(const Drive& d) const {
  const Axis a = &d == &drives_[0] ? Axis::pan : Axis::tilt;
  return std::string{to_string(a)} + " drive (node " + std::to_string(d.cfg.node) + ")";
}

std::int32_t CanopenDriver::to_counts(const Drive& d, double rad) const {
  return detail::drive_counts(d.cfg, rad, caps_.encoder_rad_per_count);
}

double CanopenDriver::to_rad(const Drive& d, std::int32_t counts) const {
  return detail::drive_angle_rad(d.cfg, counts, caps_.encoder_rad_per_count);
}

CanopenDriver::Drive* CanopenDriver::drive_for(int node) {
  for (auto& d : drives_)
    if (d.cfg.node == node) return &d;
  return nullptr;
}

expected<void, DriverError> CanopenDriver::command(const Setpoint& setpoint) {
  if (auto ok = check_setpoint(setpoint, caps_); !ok) return ok;
  bool refused = bus_error_.has_value();
  for (const Axis a : kAxes) {
    Drive& d = drives_[index(a)];
    if (d.phase == Phase::lost || d.phase == Phase::fault) {
      refused = true;
      continue;
    }
    d.tracker->command(setpoint[a]);
  }
  if (refused) return unexpected(DriverError::lost);
  return {};
}

void CanopenDriver::send(const can_frame& f) {
  if (auto r = bus_->send(f); !r) {
    // A full transmit queue is transient; the SDO timeout will retry what mattered.
    for (auto& d : drives_) d.last_failure = "CAN send: " + r.error().what;
  }
}

void CanopenDriver::write_controlword(Drive& d, std::uint16_t value) {
  d.sdo_queue.push_back(SdoOp{{kControlword, 0}, true, value, 2});
}

void CanopenDriver::restart(Drive& d, MonoTime now) {
  d.phase = Phase::configure;
  d.config_queued = false;
  d.sdo_queue.clear();
  d.sdo_outstanding.reset();
  d.heartbeat_armed = false;
  d.handshake = Handshake::idle;
  d.sent_counts.reset();
  d.statusword.reset();
  d.tracker->reseed();
  d.next_probe = now;
}

void CanopenDriver::become_lost(Drive& d, std::string why, MonoTime now) {
  if (d.phase == Phase::lost) return;
  d.phase = Phase::lost;
  d.last_failure = std::move(why);
  d.sdo_queue.clear();  // commands stop
  d.sdo_outstanding.reset();
  d.handshake = Handshake::idle;
  d.next_probe = now + ms(kProbeMs);
}

void CanopenDriver::on_alive(Drive& d, MonoTime now) {
  d.consecutive_failures = 0;
  if (d.phase == Phase::lost) {
    ++d.stats.recoveries;
    restart(d, now);
  }
}

void CanopenDriver::on_statusword(Drive& d, std::uint16_t sw, MonoTime now) {
  d.statusword = sw;
  d.stats.statusword = sw;
  const DriveState s = decode_state(sw);
  if (s == DriveState::fault || s == DriveState::fault_reaction_active) {
    if (d.phase != Phase::fault) {
      d.phase = Phase::fault;
      if (d.fault_reason.empty()) d.fault_reason = "statusword reports " + std::string{to_string(s)};
      d.sdo_queue.clear();
      d.handshake = Handshake::idle;
      d.next_fault_reset = now;
    }
    return;
  }
  if (d.phase == Phase::fault) {
    d.phase = Phase::enabling;  // the fault reset worked
    d.fault_reason.clear();
  }
  if (d.phase == Phase::operational && s != DriveState::operation_enabled) {
    d.phase = Phase::enabling;  // switched off behind our back
    d.handshake = Handshake::idle;
    d.sent_counts.reset();
  }
  if (d.phase == Phase::enabling && s == DriveState::operation_enabled) {
    d.phase = Phase::operational;
    d.tracker->reseed();
  }
  if (d.handshake == Handshake::await_ack && (sw & sw::kSetPointAck) != 0) {
    write_controlword(d, cw::kEnableOperationCmd);  // clear new set-point: the handshake's second half
    d.handshake = Handshake::clearing;
    ++d.stats.setpoints_acked;
  }
}

void CanopenDriver::on_position(Drive& d, std::int32_t counts, MonoTime now) {
  d.measured.take(counts, to_rad(d, counts), now);
  d.stats.position_counts = counts;
}

void CanopenDriver::on_sdo_reply(Drive& d, const SdoReply& r, MonoTime now) {
  if (!d.sdo_outstanding || !(d.sdo_outstanding->address == r.address)) return;  // stale or foreign
  const SdoOp op = *d.sdo_outstanding;
  d.sdo_outstanding.reset();
  on_alive(d, now);
  if (r.kind == SdoReplyKind::abort) {
    ++d.stats.sdo_aborts;
    char idx[16];
    std::snprintf(idx, sizeof idx, "0x%04X", op.address.index);
    d.last_abort = std::string{op.write ? "write " : "read "} + idx + ": " + describe_abort(r.value);
    if (op.write && op.address.index == kTargetPosition) d.sent_counts.reset();
    return;
  }
  if (op.write) {
    if (op.address.index == kProducerHeartbeat) {
      d.heartbeat_armed = true;
      d.heartbeat_deadline = now + ms(cfg_.heartbeat_timeout_ms);
    }
    if (op.address.index == kTargetPosition) d.sent_counts = static_cast<std::int32_t>(op.value);
    if (op.address.index == kControlword) {
      d.last_controlword = static_cast<std::uint16_t>(op.value);
      if (d.handshake == Handshake::clearing && op.value == cw::kEnableOperationCmd) d.handshake = Handshake::idle;
    }
    d.last_abort.clear();
    return;
  }
  if (r.kind != SdoReplyKind::upload_data) return;
  if (op.address.index == kStatusword) on_statusword(d, static_cast<std::uint16_t>(r.value), now);
  if (op.address.index == kPositionActual) on_position(d, static_cast<std::int32_t>(r.value), now);
}

void CanopenDriver::on_frame(const can_frame& f, MonoTime now) {
  const std::uint32_t cob = f.can_id & CAN_SFF_MASK;
  const std::uint32_t fn = function_of(cob);
  Drive* d = drive_for(node_of(cob));
  if (!d) return;
  if (fn == kCobHeartbeat) {
    const auto st = parse_heartbeat(f);
    if (!st) return;
    ++d->stats.heartbeats;
    const bool was_lost = d->phase == Phase::lost;
    on_alive(*d, now);
    if (d->heartbeat_armed) d->heartbeat_deadline = now + ms(cfg_.heartbeat_timeout_ms);
    if (was_lost) return;
    // A boot-up message: it restarted and lost its configuration.
    if (*st == NmtState::boot_up) {
      restart(*d, now);
      return;
    }
    // Not operational long after we started it (a stray NMT stop, a local reset): start it again.
    if (*st != NmtState::operational && (d->phase == Phase::enabling || d->phase == Phase::operational) &&
        now - d->nmt_start_sent > ms(cfg_.heartbeat_timeout_ms)) {
      send(make_nmt(NmtCommand::start, d->cfg.node));
      d->nmt_start_sent = now;
    }
    return;
  }
  if (fn == kCobEmcy) {
    const auto e = parse_emcy(f);
    if (!e) return;
    ++d->stats.emergencies;
    if (e->error_code == 0) return;  // error reset: the statusword tells the rest
    d->fault_reason = "EMCY " + describe_emcy(e->error_code);
    if (d->phase != Phase::lost && d->phase != Phase::fault) {
      d->phase = Phase::fault;
      d->sdo_queue.clear();
      d->handshake = Handshake::idle;
      d->next_fault_reset = now;
    }
    return;
  }
  if (fn == kCobSdoTx) {
    if (auto r = parse_sdo_reply(f)) on_sdo_reply(*d, *r, now);
    return;
  }
  if (cfg_.tpdo > 0 && cob == tpdo_cob(cfg_.tpdo, d->cfg.node)) {
    const auto p = parse_status_position_pdo(f);
    if (!p) return;
    ++d->stats.pdos;
    on_alive(*d, now);
    on_position(*d, p->position_counts, now);
    on_statusword(*d, p->statusword, now);
  }
}

void CanopenDriver::plan(Drive& d, Axis a, MonoTime now) {
  switch (d.phase) {
    case Phase::lost:
      if (now >= d.next_probe && !d.sdo_outstanding && d.sdo_queue.empty()) {
        d.sdo_queue.push_back(SdoOp{{kStatusword, 0}, false, 0, 2});
        d.next_probe = now + ms(kProbeMs);
      }
      return;
    case Phase::configure:
      if (!d.config_queued) {
        d.sdo_queue.push_back(SdoOp{{kProducerHeartbeat, 0}, true, static_cast<std::uint32_t>(cfg_.heartbeat_period_ms), 2});
        d.sdo_queue.push_back(SdoOp{{kModesOfOperation, 0}, true, static_cast<std::uint32_t>(kModeProfilePosition), 1});
        d.sdo_queue.push_back(SdoOp{{kProfileVelocity, 0}, true, cfg_.profile_velocity_cps, 4});
        d.sdo_queue.push_back(SdoOp{{kProfileAccel, 0}, true, cfg_.profile_accel_cps2, 4});
        d.sdo_queue.push_back(SdoOp{{kProfileDecel, 0}, true, cfg_.profile_accel_cps2, 4});
        d.config_queued = true;
      } else if (d.sdo_queue.empty() && !d.sdo_outstanding) {
        send(make_nmt(NmtCommand::start, d.cfg.node));
        d.nmt_start_sent = now;
        d.phase = Phase::enabling;
        d.statusword.reset();
      }
      return;
    case Phase::enabling:
      if (!d.sdo_queue.empty() || d.sdo_outstanding) return;
      if (d.statusword) {
        if (const auto cwv = next_controlword(decode_state(*d.statusword))) write_controlword(d, *cwv);
      }
      d.sdo_queue.push_back(SdoOp{{kStatusword, 0}, false, 0, 2});
      return;
    case Phase::fault:
      if (now >= d.next_fault_reset && d.sdo_queue.empty() && !d.sdo_outstanding) {
        // Fault reset acts on a rising edge of bit 7.
        if (d.last_controlword & cw::kFaultReset) write_controlword(d, cw::kDisableVoltage);
        write_controlword(d, cw::kFaultReset);
        write_controlword(d, cw::kDisableVoltage);
        d.sdo_queue.push_back(SdoOp{{kStatusword, 0}, false, 0, 2});
        d.next_fault_reset = now + ms(kFaultResetMs);
      }
      return;
    case Phase::operational: {
      if (!d.sdo_queue.empty() || d.sdo_outstanding) return;
      std::optional<double> measured;
      if (d.measured.counts) measured = d.measured.angle_rad;
      const auto target = d.tracker->update(measured, now, caps_.limit(a));
      if (d.handshake == Handshake::idle && target) {
        const std::int32_t counts = to_counts(d, *target);
        if (!d.sent_counts || *d.sent_counts != counts) {
          d.sdo_queue.push_back(SdoOp{{kTargetPosition, 0}, true, static_cast<std::uint32_t>(counts), 4});
          write_controlword(d, kSetPointCmd);
          d.handshake = Handshake::await_ack;
          d.handshake_cycles = 0;
        }
      } else if (d.handshake == Handshake::await_ack && ++d.handshake_cycles > kAckWaitCycles) {
        d.sdo_queue.push_back(SdoOp{{kStatusword, 0}, false, 0, 2});  // the TPDO did not show the ack
        d.handshake_cycles = 0;
      }
      if (cfg_.tpdo == 0) {
        d.sdo_queue.push_back(SdoOp{{kPositionActual, 0}, false, 0, 4});
        d.sdo_queue.push_back(SdoOp{{kStatusword, 0}, false, 0, 2});
      }
      return;
    }
  }
}

void CanopenDriver::send_sdo(Drive& d, MonoTime now) {
  if (d.sdo_outstanding || d.sdo_queue.empty()) return;
  d.sdo_outstanding = d.sdo_queue.front();
  d.sdo_queue.pop_front();
  const SdoOp& op = *d.sdo_outstanding;
  send(op.write ? make_sdo_download(d.cfg.node, op.address, op.value, op.size) : make_sdo_upload(d.cfg.node, op.address));
  d.sdo_sent = now;
}

void CanopenDriver::poll(MonoTime now) {
  if (bus_error_) return;
  for (int i = 0; i < 1024; ++i) {
    auto r = bus_->receive();
    if (!r) {
      if (r.error().code != CanErrorCode::overflow) {
        bus_error_ = r.error().what;
        return;
      }
      continue;
    }
    if (!*r) break;
    on_frame(**r, now);
  }
  for (auto& d : drives_) {
    if (d.sdo_outstanding && now - d.sdo_sent > ms(cfg_.sdo_timeout_ms)) {
      ++d.stats.sdo_timeouts;
      char idx[16];
      std::snprintf(idx, sizeof idx, "0x%04X", d.sdo_outstanding->address.index);
      d.sdo_outstanding.reset();
      d.last_failure = "no SDO answer for " + std::string{idx} + " within " + std::to_string(cfg_.sdo_timeout_ms) + " ms";
      if (d.phase != Phase::lost && ++d.consecutive_failures >= cfg_.lost_after_timeouts)
        become_lost(d, d.last_failure + " (" + std::to_string(d.consecutive_failures) + " in a row)", now);
    }
    if (d.heartbeat_armed && d.phase != Phase::lost && now > d.heartbeat_deadline)
      become_lost(d, "heartbeat missing for more than " + std::to_string(cfg_.heartbeat_timeout_ms) + " ms", now);
  }
  const bool cycle = now >= next_cycle_;
  if (cycle) next_cycle_ = std::max(next_cycle_ + ms(cfg_.cycle_ms), now);
  for (const Axis a : kAxes) {
    Drive& d = drives_[index(a)];
    if (cycle || d.phase == Phase::configure) plan(d, a, now);
    send_sdo(d, now);
    d.stats.phase = d.phase;
  }
}

Attitude CanopenDriver::attitude() const {
  return detail::attitude_of(drives_[index(Axis::pan)].measured, drives_[index(Axis::tilt)].measured);
}

Health CanopenDriver::health() const {
  if (bus_error_) return Health{HealthState::lost, "CAN bus " + cfg_.interface + ": " + *bus_error_};
  for (const auto& d : drives_) {
    if (d.phase == Phase::lost) return Health{HealthState::lost, name(d) + " lost: " + d.last_failure};
    if (d.phase == Phase::fault) return Health{HealthState::lost, name(d) + " fault: " + d.fault_reason};
  }
  for (const auto& d : drives_) {
    if (d.phase != Phase::operational) {
      std::string why = name(d) + " " + std::string{to_string(d.phase)};
      if (d.statusword) why += " (" + std::string{to_string(decode_state(*d.statusword))} + ")";
      return Health{HealthState::degraded, why};
    }
    if (d.consecutive_failures > 0) return Health{HealthState::degraded, name(d) + ": " + d.last_failure};
    if (!d.last_abort.empty()) return Health{HealthState::degraded, name(d) + " refused " + d.last_abort};
  }
  return Health{};
}

CanopenDriver::AxisStats CanopenDriver::stats(Axis a) const { return drives_[index(a)].stats; }

}  // namespace skytrack::gimbal
