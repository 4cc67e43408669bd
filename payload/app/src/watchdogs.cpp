#include <skytrack/payload/watchdogs.hpp>

namespace skytrack::payload {

LinkEvent LinkWatchdog::heartbeat(MonoTime now) {
  last_ = now;
  switch (state_) {
    case State::never_seen:
      state_ = State::up;
      return LinkEvent::connected;
    case State::lost:
      state_ = State::up;
      return LinkEvent::back;
    case State::up:
      return LinkEvent::none;
  }
  return LinkEvent::none;
}

LinkEvent LinkWatchdog::poll(MonoTime now) {
  if (state_ == State::up && now - last_ >= timeout_) {
    state_ = State::lost;
    ++lost_count_;
    return LinkEvent::lost;
  }
  return LinkEvent::none;
}

void ManualControl::setpoint(const ManualSetpoint& sp, MonoTime now) {
  // Angles persist from one setpoint to the next unless replaced; rates are full-state each time.
  if (!std::isnan(sp.pitch_rad)) last_.pitch_rad = sp.pitch_rad;
  if (!std::isnan(sp.yaw_rad)) last_.yaw_rad = sp.yaw_rad;
  last_.pitch_rate_rads = sp.pitch_rate_rads;
  last_.yaw_rate_rads = sp.yaw_rate_rads;
  last_at_ = now;
  rates_zeroed_ = false;
}

void ManualControl::link_lost() {
  last_.pitch_rate_rads = std::nan("");
  last_.yaw_rate_rads = std::nan("");
  rates_zeroed_ = true;
}

void ManualControl::release() {
  last_ = ManualSetpoint{};
  last_at_.reset();
  rates_zeroed_ = true;
}

void ManualControl::poll(MonoTime now) {
  if (!rates_zeroed_ && last_at_ && now - *last_at_ > timeout_) {
    rates_zeroed_ = true;
    const bool was_moving = (!std::isnan(last_.pitch_rate_rads) && last_.pitch_rate_rads != 0.0) ||
                            (!std::isnan(last_.yaw_rate_rads) && last_.yaw_rate_rads != 0.0);
    if (was_moving) ++timeouts_;
    last_.pitch_rate_rads = std::nan("");
    last_.yaw_rate_rads = std::nan("");
  }
}

ManualOutput ManualControl::output(MonoTime now) const {
  ManualOutput out;
  const bool fresh = last_at_ && now - *last_at_ <= timeout_ && !rates_zeroed_;
  const auto rate = [fresh](double r) { return fresh && !std::isnan(r) ? r : 0.0; };
  out.pitch_rate_rads = rate(last_.pitch_rate_rads);
  out.yaw_rate_rads = rate(last_.yaw_rate_rads);
  if (!std::isnan(last_.pitch_rad)) out.pitch_rad = last_.pitch_rad;
  if (!std::isnan(last_.yaw_rad)) out.yaw_rad = last_.yaw_rad;
  out.active = out.pitch_rate_rads != 0.0 || out.yaw_rate_rads != 0.0 || out.pitch_rad || out.yaw_rad;
  return out;
}

}  // namespace skytrack::payload
