#include <skytrack/gimbal/control_law.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace skytrack::gimbal {
namespace {
constexpr double kMaxStepS = 0.2;   // a longer gap between steps is treated as a fresh start
constexpr double kDefaultStepS = 1.0 / 30.0;
}  // namespace

double CameraModel::focal_px() const { return (width_px / 2.0) / std::tan(hfov_rad / 2.0); }

FieldErrors CameraModel::validate() const {
  FieldErrors bad;
  if (width_px < 2 || width_px > 20000) bad.push_back({"width_px", "must be in 2…20000, got " + std::to_string(width_px)});
  if (height_px < 2 || height_px > 20000) bad.push_back({"height_px", "must be in 2…20000, got " + std::to_string(height_px)});
  if (!std::isfinite(hfov_rad) || hfov_rad <= 0.0 || hfov_rad >= std::numbers::pi) bad.push_back({"hfov_rad", "must be in (0, π) rad"});
  return bad;
}

std::array<double, kAxisCount> pixel_to_angle_error(const CameraModel& cam, PixelPoint p) {
  const double f = cam.focal_px();
  const double dx = p.x_px - cam.width_px / 2.0;
  const double dy_up = cam.height_px / 2.0 - p.y_px;
  return {std::atan(dx / f), std::atan(dy_up / f)};
}

std::int32_t angle_to_counts(double rad, double rad_per_count) {
  const double c = std::round(rad / rad_per_count);
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  if (!std::isfinite(c)) return 0;
  return static_cast<std::int32_t>(std::clamp(c, lo, hi));
}

PixelVelocity image_velocity_from_rates(const CameraModel& cam, double pan_rads, double tilt_rads) {
  // Panning right moves the scene left in the image; tilting up moves it down (+y).
  const double f = cam.focal_px();
  return {-pan_rads * f, tilt_rads * f};
}

ControlLaw::ControlLaw(ControlParams params, CameraModel camera, Capabilities caps)
    : params_{params}, camera_{camera}, caps_{std::move(caps)}, focal_px_{camera.focal_px()} {}

void ControlLaw::set_camera(const CameraModel& camera) {
  camera_ = camera;
  focal_px_ = camera.focal_px();
}

void ControlLaw::reset() {
  last_rate_ = {};
  last_error_ = {};
  d_error_ = {};
  last_time_.reset();
  last_track_time_.reset();
}

double ControlLaw::step_dt(MonoTime now) const {
  if (!last_time_) return kDefaultStepS;
  const double dt = seconds_between(*last_time_, now);
  return (dt > 0.0 && dt <= kMaxStepS) ? dt : kDefaultStepS;
}

ControlOutput ControlLaw::track(const TrackInput& in, const Attitude& now_att, MonoTime now) {
  auto errors = pixel_to_angle_error(camera_, in.target_px);
  const double latency_s = std::max(0.0, seconds_between(in.capture_time, now));
  std::array<double, kAxisCount> target_rate{};
  if (in.velocity_pxs) {
    // d/dt atan(d/f) = f·ḋ / (f² + d²), per axis; tilt uses the upward image coordinate.
    const double dx = in.target_px.x_px - camera_.width_px / 2.0;
    const double dy_up = camera_.height_px / 2.0 - in.target_px.y_px;
    const double f = focal_px_;
    target_rate[0] = f * in.velocity_pxs->vx_pxs / (f * f + dx * dx);
    target_rate[1] = f * -in.velocity_pxs->vy_pxs / (f * f + dy_up * dy_up);
    if (params_.ff_raw_image >= 0.5) {
      const Attitude& seen = in.attitude_at_capture.value_or(now_att);
      target_rate[0] += seen.pan_rate_rads;
      target_rate[1] += seen.tilt_rate_rads;
    }
  }
  if (params_.latency_comp >= 0.5 && in.attitude_at_capture && in.attitude_at_capture->valid && now_att.valid) {
    errors[0] -= now_att.pan_rad - in.attitude_at_capture->pan_rad;
    errors[1] -= now_att.tilt_rad - in.attitude_at_capture->tilt_rad;
    errors[0] += target_rate[0] * latency_s * params_.ff_gain;
    errors[1] += target_rate[1] * latency_s * params_.ff_gain;
  }

  const bool fresh = !last_track_time_ || seconds_between(*last_track_time_, now) > kMaxStepS ||
                     seconds_between(*last_track_time_, now) <= 0.0;
  const double dt = fresh ? kDefaultStepS : seconds_between(*last_track_time_, now);
  const double alpha = dt / (dt + 1.0 / (2.0 * std::numbers::pi * std::max(params_.d_cutoff_hz, 1e-3)));
  const double deadband_rad = std::atan(params_.deadband_px / focal_px_);
  std::array<double, kAxisCount> rates{};
  std::array<bool, kAxisCount> in_deadband{};
  for (std::size_t i = 0; i < kAxisCount; ++i) {
    const double raw_d = fresh ? 0.0 : (errors[i] - last_error_[i]) / dt;
    d_error_[i] = fresh ? 0.0 : d_error_[i] + alpha * (raw_d - d_error_[i]);
    last_error_[i] = errors[i];
    in_deadband[i] = std::abs(errors[i]) < deadband_rad;
    const double pd = in_deadband[i] ? 0.0 : params_.kp_per_s * errors[i] + params_.kd_s * d_error_[i];
    rates[i] = pd + params_.ff_gain * target_rate[i];
  }
  last_track_time_ = now;
  return finish(rates, errors, in_deadband, now_att, now, params_.angle_output >= 0.5);
}

ControlOutput ControlLaw::manual(const ManualInput& in, const Attitude& now_att, MonoTime now) {
  const double age_s = seconds_between(in.stamp, now);
  const bool expired = age_s > params_.manual_timeout_s || !std::isfinite(in.pan) || !std::isfinite(in.tilt);
  std::array<double, kAxisCount> rates{};
  if (!expired) {
    rates[0] = std::clamp(in.pan, -1.0, 1.0) * params_.manual_rate_rads;
    rates[1] = std::clamp(in.tilt, -1.0, 1.0) * params_.manual_rate_rads;
  }
  last_track_time_.reset();
  auto out = finish(rates, {}, {}, now_att, now, false);
  out.manual_expired = expired;
  return out;
}

ControlOutput ControlLaw::hold(const Attitude& now_att, MonoTime now) {
  last_track_time_.reset();
  return finish({}, {}, {}, now_att, now, false);
}

ControlOutput ControlLaw::finish(std::array<double, kAxisCount> rates, std::array<double, kAxisCount> errors,
                                 std::array<bool, kAxisCount> deadband, const Attitude& now_att, MonoTime now,
                                 bool angle_setpoints) {
  const double dt = step_dt(now);
  ControlOutput out;
  out.setpoint.stamp = now;
  for (const Axis a : kAxes) {
    const std::size_t i = index(a);
    const AxisLimits& lim = caps_.limit(a);
    const double margin = std::clamp(params_.soft_margin_rad, 0.0, (lim.max_rad - lim.min_rad) / 2.0);
    const double soft_min = lim.min_rad + margin;
    const double soft_max = lim.max_rad - margin;
    const double angle = now_att.valid ? now_att.angle_rad(a) : 0.0;
    const double accel = std::min(params_.max_accel_rads2, lim.max_accel_rads2);
    const double max_rate = std::min(params_.max_rate_rads, lim.max_rate_rads);

    double rate = std::clamp(rates[i], -max_rate, max_rate);
    const double max_dv = accel * dt;
    rate = std::clamp(rate, last_rate_[i] - max_dv, last_rate_[i] + max_dv);
    // Soft stops last: safety wins over smoothness.
    const double lead = std::max(0.0, params_.stop_lead_s);
    const auto allowed = [&](double distance) {
      return accel * (std::sqrt(lead * lead + 2.0 * std::max(0.0, distance) / accel) - lead);
    };
    const double up_allowed = allowed(soft_max - angle);
    const double down_allowed = allowed(angle - soft_min);
    bool cut = false;
    if (rate > up_allowed) { rate = up_allowed; cut = true; }
    if (rate < -down_allowed) { rate = -down_allowed; cut = true; }
    last_rate_[i] = rate;

    AxisOutput& o = out.axis[i];
    o.error_rad = errors[i];
    o.error_counts = angle_to_counts(errors[i], caps_.encoder_rad_per_count);
    o.target_rad = std::clamp(angle + (deadband[i] ? 0.0 : errors[i]), soft_min, soft_max);
    o.target_counts = angle_to_counts(o.target_rad, caps_.encoder_rad_per_count);
    o.rate_rads = rate;
    o.in_deadband = deadband[i];
    o.at_soft_stop = cut;
    out.setpoint[a] = angle_setpoints ? AxisSetpoint{AxisMode::angle, o.target_rad} : AxisSetpoint{AxisMode::rate, rate};
  }
  out.predicted_image_velocity_pxs = image_velocity_from_rates(camera_, out.axis[0].rate_rads, out.axis[1].rate_rads);
  last_time_ = now;
  return out;
}

}  // namespace skytrack::gimbal
