#include <skytrack/payload/frame_loop.hpp>

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include <skytrack/gimbal/params.hpp>

namespace skytrack::payload {
namespace {

TrackPhase to_phase(tracking::TrackState s) {
  switch (s) {
    case tracking::TrackState::Acquiring: return TrackPhase::acquiring;
    case tracking::TrackState::Tracking: return TrackPhase::tracking;
    case tracking::TrackState::Coasting: return TrackPhase::coasting;
    case tracking::TrackState::Lost: return TrackPhase::lost;
  }
  return TrackPhase::idle;
}

}  // namespace

FrameLoop::FrameLoop(FrameLoopSettings settings, camera::Camera& camera, gimbal::GimbalDriver& driver,
                     const Clock& clock, LoopStats& stats, EventSink on_event)
    : settings_{std::move(settings)},
      camera_{camera},
      driver_{driver},
      clock_{clock},
      stats_{stats},
      on_event_{std::move(on_event)},
      epoch_{clock.now()},
      tracker_{settings_.tracker},
      law_{settings_.control, gimbal::CameraModel{}, driver.capabilities()},
      ring_{settings_.ring},
      manual_{settings_.setpoint_timeout},
      camera_backoff_{settings_.camera_backoff} {
  const auto info = camera_.info();
  double hfov_deg = settings_.hfov_deg > 0 ? settings_.hfov_deg : info.hfov_deg;
  if (!(hfov_deg > 0)) hfov_deg = 60.0;
  camera_model_ = gimbal::CameraModel{info.width_px > 0 ? info.width_px : 640,
                                      info.height_px > 0 ? info.height_px : 480,
                                      hfov_deg * std::numbers::pi / 180.0};
  law_.set_camera(camera_model_);
  // The tracker is told the image shift the gimbal causes (add_image_shift), so its Kalman velocity
  // is the target's own motion, not raw image motion: adding the gimbal rate to it again in the
  // feed-forward would be positive feedback.
  if (settings_.tracker.use_image_shift) law_.params().ff_raw_image = 0.0;
  snapshot_.width = camera_model_.width_px;  // known before the first frame (CAMERA_INFORMATION)
  snapshot_.height = camera_model_.height_px;
  snapshot_.hfov_rad = camera_model_.hfov_rad;
  frame_interval_us_.store(settings_.frames_hz > 0 ? static_cast<std::int64_t>(1e6 / settings_.frames_hz) : -1);
}

void FrameLoop::push(LoopRequest request) {
  std::lock_guard lock{requests_mutex_};
  // Only the newest joystick setpoint matters: a flood of them must not queue up behind a frame.
  if (std::holds_alternative<ManualRequest>(request) && !requests_.empty() &&
      std::holds_alternative<ManualRequest>(requests_.back())) {
    requests_.back() = std::move(request);
    return;
  }
  if (requests_.size() >= 1024) requests_.pop_front();
  requests_.push_back(std::move(request));
}

LoopSnapshot FrameLoop::snapshot() const {
  std::lock_guard lock{snapshot_mutex_};
  return snapshot_;
}

cv::Point2d FrameLoop::image_shift(const gimbal::Attitude& from, const gimbal::Attitude& to) const {
  const auto v = gimbal::image_velocity_from_rates(camera_model_, to.pan_rad - from.pan_rad, to.tilt_rad - from.tilt_rad);
  return {v.vx_pxs, v.vy_pxs};  // a "rate" over one second is the shift
}

bool FrameLoop::step() {
  try {
    return step_once();
  } catch (const std::exception& e) {
    on_fault(e.what());
    return false;
  }
}

MonoTime FrameLoop::next_step_at() const {
  const MonoTime now = clock_.now();
  if (!camera_backoff_.down()) return now;
  return std::min(camera_backoff_.retry_at(), now + settings_.idle_step);
}

bool FrameLoop::step_once() {
  if (!camera_backoff_.may_read(clock_.now())) {
    driver_.poll(clock_.now());
    serve_without_frame(take_requests());
    return false;
  }
  auto frame = read_camera();
  driver_.poll(clock_.now());
  auto batch = take_requests();
  if (!frame) {
    if (auto event = camera_backoff_.failed(frame.error().message(), clock_.now())) emit(StatusDone{*event});
    serve_without_frame(std::move(batch));
    return false;
  }
  if (auto event = camera_backoff_.succeeded()) emit(StatusDone{*event});
  step_with_frame(*frame, batch);
  fault_reported_ = false;  // a clean frame: the next fault is news again
  return true;
}

expected<camera::Frame, camera::CameraError> FrameLoop::read_camera() {
  try {
    return camera_.read();
  } catch (const std::exception& e) {
    // A backend that throws (OpenCV does for some device errors) failed to read, like any other.
    return unexpected(camera::CameraError{camera::CameraErrc::read_failed, camera_.info().uri, e.what()});
  }
}

std::deque<LoopRequest> FrameLoop::take_requests() {
  std::deque<LoopRequest> batch;
  std::lock_guard lock{requests_mutex_};
  batch.swap(requests_);
  return batch;
}

void FrameLoop::serve_without_frame(std::deque<LoopRequest> batch) {
  std::deque<LoopRequest> deferred;
  for (auto& r : batch) {
    // What needs a picture waits for the camera; the rest applies now.
    if (std::holds_alternative<SelectRequest>(r) || std::holds_alternative<TrackCommandRequest>(r) ||
        std::holds_alternative<TemplateRequest>(r)) {
      deferred.push_back(std::move(r));
    } else {
      apply(r, nullptr);
    }
  }
  if (!deferred.empty()) {
    std::lock_guard lock{requests_mutex_};
    for (auto it = deferred.rbegin(); it != deferred.rend(); ++it) requests_.push_front(std::move(*it));
  }
  command_gimbal(nullptr, driver_.attitude());
  const MonoTime now = clock_.now();
  std::lock_guard lock{snapshot_mutex_};
  snapshot_.camera_ok = false;
  snapshot_.camera_error = camera_backoff_.reason();
  snapshot_.attitude = driver_.attitude();
  snapshot_.health = driver_.health();
  snapshot_.control = mode_.control_source(manual_.output(now).active);
}

void FrameLoop::step_with_frame(const camera::Frame& frame, std::deque<LoopRequest>& batch) {
  // The gimbal's attitude when the frame was taken: the driver's latest measurement, moved back by
  // its rate over the time between that measurement and the capture.
  gimbal::Attitude att_cap = driver_.attitude();
  if (att_cap.valid) {
    const double back_s = seconds_between(frame.capture_time, att_cap.stamp);
    att_cap.pan_rad -= att_cap.pan_rate_rads * back_s;
    att_cap.tilt_rad -= att_cap.tilt_rate_rads * back_s;
    att_cap.stamp = frame.capture_time;
  }
  ring_.push(BufferedFrame{frame.id, frame.capture_time, frame.image, att_cap.pan_rad, att_cap.tilt_rad, false});
  history_.push(FrameMeta{frame.id, frame.capture_time, att_cap.pan_rad, att_cap.tilt_rad});

  for (auto& r : batch) apply(r, &frame);

  if (tracker_ready_ && mode_.engaged()) {
    if (last_capture_attitude_) tracker_.add_image_shift(image_shift(*last_capture_attitude_, att_cap));
    track(frame, att_cap);
  } else {
    last_result_.reset();
  }
  last_capture_attitude_ = att_cap;
  command_gimbal(&frame, att_cap);
  sample_frame(frame);
  offer_video(frame);

  if (last_capture_) {
    const double dt = seconds_between(*last_capture_, frame.capture_time);
    if (dt > 0) fps_smoothed_ = fps_smoothed_ > 0 ? 0.9 * fps_smoothed_ + 0.1 / dt : 1.0 / dt;
  }
  last_capture_ = frame.capture_time;
  ++frames_;
  publish(&frame);
  stats_.frame_done(clock_.now());
}

void FrameLoop::on_fault(std::string_view what) {
  // An exception left a frame's processing half done (OpenCV throws on some bad input): the tracker's
  // state cannot be trusted, so tracking stops and the gimbal holds until the ground gives a new
  // target. Reported once per run of faulty frames, so a fault on every frame is one STATUSTEXT.
  ++faults_;
  const bool was_tracking = mode_.engaged();
  mode_.disengage();
  tracker_ready_ = false;
  last_result_.reset();
  law_.reset();
  if (!fault_reported_) {
    fault_reported_ = true;
    emit(StatusDone{make_event(EventKind::loop_fault, what)});
    if (was_tracking) emit(StatusDone{make_event(EventKind::tracking_stopped, "after the fault")});
  }
  std::lock_guard lock{snapshot_mutex_};
  snapshot_.faults = faults_;
  snapshot_.phase = TrackPhase::idle;
  snapshot_.found = false;
}

void FrameLoop::apply(LoopRequest& request, const camera::Frame* current) {
  std::visit(
      [&](auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, SelectRequest>) {
          apply_selection(r, *current);
        } else if constexpr (std::is_same_v<T, TrackCommandRequest>) {
          apply_track_command(r, *current);
        } else if constexpr (std::is_same_v<T, TemplateRequest>) {
          apply_template(r, current);
        } else if constexpr (std::is_same_v<T, StopRequest>) {
          const bool was = mode_.engaged();
          mode_.disengage();
          tracker_ready_ = false;
          last_result_.reset();
          law_.reset();
          if (r.command) emit(CommandDone{r.reply, *r.command, protocol::MavResult::ACCEPTED});
          if (was) emit(StatusDone{make_event(EventKind::tracking_stopped)});
        } else if constexpr (std::is_same_v<T, ManualRequest>) {
          manual_.setpoint(r.setpoint, r.received);
        } else if constexpr (std::is_same_v<T, LinkStateRequest>) {
          if (!r.up) manual_.link_lost();
        } else if constexpr (std::is_same_v<T, ControlParamRequest>) {
          (void)gimbal::set_param(law_.params(), r.name, r.value);
        } else if constexpr (std::is_same_v<T, TrackerParamsRequest>) {
          settings_.tracker = r.params;
        }
      },
      request);
}

void FrameLoop::track(const camera::Frame& frame, const gimbal::Attitude& /*att_at_capture*/) {
  auto r = tracker_.update(frame.image, t_s(frame.capture_time));
  if (!r) {
    // A frame the tracker cannot take (size or type changed): this target cannot be followed.
    emit(StatusDone{make_event(EventKind::target_lost, tracking::to_string(r.error()))});
    tracker_ready_ = false;
    mode_.disengage();
    last_result_.reset();
    return;
  }
  last_result_ = std::move(*r);
  if (auto ev = mode_.on_phase(to_phase(last_result_->state))) emit(StatusDone{*ev});
}

FrameLoopThread::FrameLoopThread(FrameLoop& loop)
    : loop_{loop}, thread_{[this](std::stop_token stop) {
        std::mutex mutex;
        std::condition_variable_any wake;  // only the stop request wakes it early
        while (!stop.stop_requested()) {
          (void)loop_.step();  // step() never throws: faults are reported states
          const auto wait = loop_.until_next_step();
          if (wait > std::chrono::nanoseconds::zero()) {
            std::unique_lock lock{mutex};
            (void)wake.wait_for(lock, stop, wait, [] { return false; });
          }
        }
      }} {}

FrameLoopThread::~FrameLoopThread() { stop(); }

void FrameLoopThread::stop() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
}

}  // namespace skytrack::payload
