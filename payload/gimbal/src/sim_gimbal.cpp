#include <skytrack/gimbal/sim_gimbal.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>

#include <skytrack/gimbal/drive_axis.hpp>

namespace skytrack::gimbal {
namespace {
constexpr double kSubstepS = 0.001;  // integration step: small against any delay or frame period
constexpr double kHistoryS = 0.1;    // kept beyond the measurement delay

std::chrono::nanoseconds to_ns(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}
}  // namespace

SimGimbal::SimGimbal(const GimbalConfig& config, MonoTime start)
    : caps_{detail::capabilities_of(config, "sim")}, sim_{config.sim}, now_{start} {
  axes_[index(Axis::pan)].angle_rad = config.sim.initial_pan_rad;
  axes_[index(Axis::tilt)].angle_rad = config.sim.initial_tilt_rad;
  for (const Axis a : kAxes) axes_[index(a)].target = {AxisMode::angle, axes_[index(a)].angle_rad};
  history_.push_back({now_, axes_[0].angle_rad, axes_[1].angle_rad, 0.0, 0.0});
}

expected<void, DriverError> SimGimbal::command(const Setpoint& setpoint) {
  if (lost_) return unexpected(DriverError::lost);
  if (auto ok = check_setpoint(setpoint, caps_); !ok) return ok;
  const MonoTime effective = setpoint.stamp + to_ns(sim_.command_delay_s);
  // Keep the queue time-ordered; a setpoint stamped earlier than a queued one replaces the tail.
  while (!pending_.empty() && pending_.back().effective > effective) pending_.pop_back();
  pending_.push_back({effective, setpoint});
  return {};
}

void SimGimbal::set_lost(bool lost, std::string reason) {
  lost_ = lost;
  lost_reason_ = lost ? std::move(reason) : std::string{};
  if (lost) {
    pending_.clear();
    for (auto& a : axes_) a.target = {AxisMode::rate, 0.0};
  }
}

void SimGimbal::integrate(double dt_s) {
  for (const Axis a : kAxes) {
    AxisState& s = axes_[index(a)];
    const AxisLimits& lim = caps_.limit(a);
    double want_rate = 0.0;
    if (s.target.mode == AxisMode::rate) {
      want_rate = std::clamp(s.target.value, -lim.max_rate_rads, lim.max_rate_rads);
    } else {
      const double target = std::clamp(s.target.value, lim.min_rad, lim.max_rad);
      const double err = target - s.angle_rad;
      // Fastest approach that can still brake in time, and no faster than closing the gap this step.
      const double braking = std::sqrt(2.0 * lim.max_accel_rads2 * std::abs(err));
      want_rate = std::copysign(std::min({lim.max_rate_rads, braking, std::abs(err) / dt_s}), err);
    }
    const double max_dv = lim.max_accel_rads2 * dt_s;
    s.rate_rads += std::clamp(want_rate - s.rate_rads, -max_dv, max_dv);
    s.angle_rad += s.rate_rads * dt_s;
    if (s.angle_rad <= lim.min_rad) {
      s.angle_rad = lim.min_rad;
      s.rate_rads = std::max(0.0, s.rate_rads);  // hard stop
    } else if (s.angle_rad >= lim.max_rad) {
      s.angle_rad = lim.max_rad;
      s.rate_rads = std::min(0.0, s.rate_rads);
    }
  }
}

void SimGimbal::step(MonoTime now) {
  // A gap longer than this (first poll long after construction) is skipped, not integrated.
  constexpr double kMaxGapS = 5.0;
  if (seconds_between(now_, now) > kMaxGapS) now_ = now - to_ns(kMaxGapS);
  while (now_ < now) {
    const double remaining = seconds_between(now_, now);
    const double dt = std::min(kSubstepS, remaining);
    MonoTime next = now_ + to_ns(dt);
    if (next <= now_ || dt >= remaining) next = now;
    while (!pending_.empty() && pending_.front().effective <= now_) {
      for (const Axis a : kAxes) axes_[index(a)].target = pending_.front().setpoint[a];
      pending_.pop_front();
    }
    integrate(seconds_between(now_, next));
    now_ = next;
    const auto& p = axes_[index(Axis::pan)];
    const auto& t = axes_[index(Axis::tilt)];
    history_.push_back({now_, p.angle_rad, t.angle_rad, p.rate_rads, t.rate_rads});
  }
  const MonoTime keep_from = now_ - to_ns(sim_.measurement_delay_s + kHistoryS);
  while (history_.size() > 1 && history_[1].t <= keep_from) history_.pop_front();
}

double SimGimbal::quantise(double rad) const {
  return std::round(rad / caps_.encoder_rad_per_count) * caps_.encoder_rad_per_count;
}

Attitude SimGimbal::attitude() const {
  const MonoTime when = now_ - to_ns(sim_.measurement_delay_s);
  // The newest sample not younger than `when` (the oldest one if all are).
  auto it = std::upper_bound(history_.begin(), history_.end(), when,
                             [](MonoTime t, const Sample& s) { return t < s.t; });
  const Sample* pick = it == history_.begin() ? &history_.front() : &*std::prev(it);
  Attitude a;
  a.pan_rad = quantise(pick->pan_rad);
  a.tilt_rad = quantise(pick->tilt_rad);
  a.pan_rate_rads = pick->pan_rate_rads;
  a.tilt_rate_rads = pick->tilt_rate_rads;
  a.stamp = pick->t;
  a.valid = true;
  return a;
}

Attitude SimGimbal::true_attitude() const {
  const auto& p = axes_[index(Axis::pan)];
  const auto& t = axes_[index(Axis::tilt)];
  return Attitude{p.angle_rad, t.angle_rad, p.rate_rads, t.rate_rads, now_, true};
}

Health SimGimbal::health() const {
  if (lost_) return Health{HealthState::lost, lost_reason_};
  return Health{};
}

}  // namespace skytrack::gimbal
