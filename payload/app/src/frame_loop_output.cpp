// The frame loop's outputs: the gimbal command of each step, the sampled frames for the ground, the
// frames for the live video stream and the snapshot the ground link reads (frame_loop.hpp).
#include <skytrack/payload/frame_loop.hpp>

#include <algorithm>
#include <cmath>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace skytrack::payload {

gimbal::ControlOutput FrameLoop::tracker_output(const camera::Frame* frame, const gimbal::Attitude& att_cap,
                                               const gimbal::Attitude& att_now, MonoTime now) {
  if (frame == nullptr || !last_result_) return law_.hold(att_now, now);
  const auto& r = *last_result_;
  const double unit = settings_.tracker.kalman_time_unit_s;
  gimbal::TrackInput in;
  in.target_px = {r.position.x, r.position.y};
  if (unit > 0) in.velocity_pxs = gimbal::PixelVelocity{r.kalman.x(2) / unit, r.kalman.x(3) / unit};
  in.capture_time = frame->capture_time;
  if (att_cap.valid) in.attitude_at_capture = att_cap;
  return law_.track(in, att_now, now);
}

gimbal::Setpoint FrameLoop::manual_setpoint(const ManualOutput& mo, const gimbal::Attitude& att_now, MonoTime now) {
  // The manager's setpoints (device role) are rad/s as given: not the joystick's −1..1 through the law, whose
  // manual step would also reset the tracking law that is asking the manager.
  if (mo.pitch_rad || mo.yaw_rad || settings_.ask_manager) {
    // Angles (MAVLink pitch = our tilt, yaw = our pan) on the axes given, rates on the others.
    const double max = law_.params().max_rate_rads;
    auto sp = gimbal::Setpoint::rates(std::clamp(mo.yaw_rate_rads, -max, max), std::clamp(mo.pitch_rate_rads, -max, max), now);
    if (mo.yaw_rad) sp[gimbal::Axis::pan] = {gimbal::AxisMode::angle, *mo.yaw_rad};
    if (mo.pitch_rad) sp[gimbal::Axis::tilt] = {gimbal::AxisMode::angle, *mo.pitch_rad};
    return sp;
  }
  // Stamped with the setpoint's arrival, so both watchdogs bite: watchdogs.setpoint_timeout_ms (config)
  // and the law's GMB_MAN_TOUT (a parameter the operator can set in flight); the shorter one wins.
  const double full = std::max(1e-6, law_.params().manual_rate_rads);
  return law_.manual(gimbal::ManualInput{std::clamp(mo.yaw_rate_rads / full, -1.0, 1.0),
                                         std::clamp(mo.pitch_rate_rads / full, -1.0, 1.0),
                                         manual_.last_setpoint_at().value_or(now)},
                     att_now, now)
      .setpoint;
}

// Device role: the tracking law runs as in the manager role, but its output goes to the gimbal manager, which
// decides (its own sources, RC, a mission) and sends GIMBAL_DEVICE_SET_ATTITUDE; one request per frame, and a
// zero-rate stop when tracking ends so the manager does not keep turning.
void FrameLoop::ask_manager(bool tracking, const camera::Frame* frame, const gimbal::Attitude& att_cap,
                            const gimbal::Attitude& att_now, MonoTime now) {
  if (!tracking) {
    if (asking_manager_) emit(ManagerPointing{ManualSetpoint{std::nan(""), std::nan(""), 0.0, 0.0}, true});
    asking_manager_ = false;
    return;
  }
  if (frame == nullptr) return;  // between frames the manager keeps the last request (its own timeout applies)
  const gimbal::ControlOutput out = tracker_output(frame, att_cap, att_now, now);
  ManualSetpoint want;
  if (out.setpoint[gimbal::Axis::pan].mode == gimbal::AxisMode::angle) {
    want.yaw_rad = out[gimbal::Axis::pan].target_rad;
    want.pitch_rad = out[gimbal::Axis::tilt].target_rad;
  } else {
    want.yaw_rate_rads = out[gimbal::Axis::pan].rate_rads;
    want.pitch_rate_rads = out[gimbal::Axis::tilt].rate_rads;
  }
  asking_manager_ = true;
  emit(ManagerPointing{want, false});
}

void FrameLoop::command_gimbal(const camera::Frame* frame, const gimbal::Attitude& att_cap) {
  const MonoTime now = clock_.now();
  manual_.poll(now);
  const ManualOutput mo = manual_.output(now);
  const gimbal::Attitude att_now = driver_.attitude();
  ControlSource src = mode_.control_source(mo.active);
  if (settings_.ask_manager) {
    ask_manager(mode_.control_source(false) == ControlSource::tracker, frame, att_cap, att_now, now);
    if (src == ControlSource::tracker) src = ControlSource::hold;  // only the manager moves the device
  }
  gimbal::Setpoint sp;
  switch (src) {
    case ControlSource::manual: sp = manual_setpoint(mo, att_now, now); break;
    case ControlSource::tracker: sp = tracker_output(frame, att_cap, att_now, now).setpoint; break;
    case ControlSource::hold: sp = law_.hold(att_now, now).setpoint; break;
  }
  const auto health = driver_.health();
  if (!health.usable()) {
    if (!gimbal_unhealthy_) {
      gimbal_unhealthy_ = true;
      emit(StatusDone{make_event(EventKind::gimbal_unhealthy, health.reason)});
    }
    return;  // a lost controller is not commanded
  }
  if (gimbal_unhealthy_) {
    gimbal_unhealthy_ = false;
    emit(StatusDone{make_event(EventKind::gimbal_healthy)});
  }
  if (driver_.command(sp) && frame != nullptr) {
    const MonoTime sent = clock_.now();
    stats_.command_sent(frame->capture_time, sent);
    last_latency_ms_ = seconds_between(frame->capture_time, sent) * 1e3;
  }
  last_setpoint_ = sp;
}

void FrameLoop::sample_frame(const camera::Frame& frame) {
  const auto interval_us = frame_interval_us_.load();
  if (interval_us <= 0 || frame.image.empty()) return;
  if (last_frame_sent_ &&
      frame.capture_time - *last_frame_sent_ < std::chrono::microseconds{interval_us}) {
    return;
  }
  last_frame_sent_ = frame.capture_time;
  cv::Mat small = frame.image;
  if (frame.image.cols > settings_.frame_max_width) {
    const double k = static_cast<double>(settings_.frame_max_width) / frame.image.cols;
    cv::resize(frame.image, small, cv::Size{}, k, k, cv::INTER_AREA);
  }
  SampledFrame out;
  out.frame_id = static_cast<std::uint32_t>(frame.id);
  out.capture_time_usec = to_unix_us(frame.capture_wall);
  out.width = small.cols;
  out.height = small.rows;
  if (!cv::imencode(".jpg", small, out.jpeg, {cv::IMWRITE_JPEG_QUALITY, settings_.frame_jpeg_quality})) return;
  ring_.mark_sampled(frame.id);  // the operator may draw on this one: kept keep_s, not recent_s
  emit(std::move(out));
}

void FrameLoop::offer_video(const camera::Frame& frame) {
  if (video_ == nullptr) return;
  video::Overlay o;
  if (last_result_) {
    o.box = last_result_->box;
    o.found = last_result_->found;
    o.window = last_result_->search_window;
  }
  video_->offer(frame, o);
}

void FrameLoop::publish(const camera::Frame* frame) {
  const MonoTime now = clock_.now();
  std::lock_guard lock{snapshot_mutex_};
  auto& s = snapshot_;
  if (frame != nullptr) {
    s.have_frame = true;
    s.frame_id = frame->id;
    s.capture_wall = frame->capture_wall;
    s.capture_time = frame->capture_time;
    s.width = frame->image.cols;
    s.height = frame->image.rows;
  }
  s.hfov_rad = camera_model_.hfov_rad;
  s.phase = mode_.engaged() ? mode_.phase() : TrackPhase::idle;
  s.control = mode_.control_source(manual_.output(now).active);
  s.source = mode_.source();
  s.camera_ok = true;
  s.camera_error.clear();
  if (last_result_) {
    const auto& r = *last_result_;
    const double unit = settings_.tracker.kalman_time_unit_s > 0 ? settings_.tracker.kalman_time_unit_s : 1.0;
    s.found = r.found;
    s.position = r.position;
    s.box = r.box;
    s.score = r.found ? r.score : std::nan("");
    s.rotation_deg = r.rotation_deg;
    s.scale = r.scale;
    s.window = r.search_window;
    s.vx_pxs = r.kalman.x(2) / unit;
    s.vy_pxs = r.kalman.x(3) / unit;
    s.sigma_x_px = std::sqrt(std::max(0.0, r.kalman.P(0, 0)));
    s.sigma_y_px = std::sqrt(std::max(0.0, r.kalman.P(1, 1)));
    s.process_ms = r.process_ms;
  } else {
    s.found = false;
    s.position = {std::nan(""), std::nan("")};
    s.box = {};
    s.score = std::nan("");
    s.window = {};
    s.vx_pxs = s.vy_pxs = 0;
    s.process_ms = 0;
  }
  s.fps = fps_smoothed_;
  s.latency_ms = last_latency_ms_;
  s.attitude = driver_.attitude();
  s.health = driver_.health();
}

}  // namespace skytrack::payload
