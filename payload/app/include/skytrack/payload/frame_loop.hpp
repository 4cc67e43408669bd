#pragma once
// The on-board loop: capture a frame → tracker → control law → gimbal driver, once per frame.
// FrameLoop is the logic, stepped by whoever owns it: FrameLoopThread in skytrack-payload (real
// clock), or a test with a FakeClock and a fast-paced sim camera (the loop faster than real time).
//
// Requests from the ground arrive through push() (any thread) and are applied at the start of the
// next step; results and events leave through the `on_event` callback, on the loop's thread.
//
// Faults become states, never a silent retry: a camera that fails is reported once and asked again
// at growing intervals (camera_backoff.hpp) while the gimbal is still served every idle_step; an
// exception out of a frame's processing stops tracking, holds the gimbal and is reported.
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>

#include <skytrack/camera/camera.hpp>
#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/gimbal/driver.hpp>
#include <skytrack/payload/camera_backoff.hpp>
#include <skytrack/payload/frame_ring.hpp>
#include <skytrack/payload/loop_messages.hpp>
#include <skytrack/payload/loop_stats.hpp>
#include <skytrack/payload/mode_logic.hpp>
#include <skytrack/payload/watchdogs.hpp>
#include <skytrack/tracking/tracker.hpp>
#include <skytrack/video/stream.hpp>

namespace skytrack::payload {

struct FrameLoopSettings {
  tracking::Params tracker = tracking::Params::defaults();
  gimbal::ControlParams control;
  FrameRingLimits ring;
  SelectionRules selection;
  std::chrono::milliseconds setpoint_timeout{500};
  double frames_hz = 1.0;             // sampled frames for the ground (0 = none)
  int frame_jpeg_quality = 60;
  int frame_max_width = 320;
  double hfov_deg = 0.0;              // 0 = the camera's own (sim, crop), else 60
  int track_point_side_px = 48;       // CAMERA_TRACK_POINT with radius 0: the box side
  CameraBackoffSettings camera_backoff;             // retries of a failed camera
  std::chrono::milliseconds idle_step{20};          // gimbal service while no frame comes
  // gimbal.role device: tracking asks the gimbal manager to point (ManagerPointing events) and the gimbal
  // follows the manager's GIMBAL_DEVICE_SET_ATTITUDE (ManualRequest), in rad/s as given; false: the tracker
  // drives the gimbal itself.
  bool ask_manager = false;
};

class FrameLoop {
 public:
  using EventSink = std::function<void(LoopEvent)>;

  FrameLoop(FrameLoopSettings settings, camera::Camera& camera, gimbal::GimbalDriver& driver, const Clock& clock,
            LoopStats& stats, EventSink on_event);

  // Thread-safe.
  void push(LoopRequest request);
  [[nodiscard]] LoopSnapshot snapshot() const;
  // How often a sampled frame is sent (SET_MESSAGE_INTERVAL for SKYTRACK_FRAME_CHUNK); ≤ 0 = never.
  void set_frame_interval_us(std::int64_t interval_us) { frame_interval_us_.store(interval_us); }
  // Where every frame goes after it was tracked (the live video stream), with the track box; nullptr = none.
  // Set before the loop runs; the sink must outlive it.
  void set_video_sink(video::FrameSink* sink) { video_ = sink; }

  // One frame: waits for the camera (at most its timeout). Never throws; returns false when no frame
  // was processed (the camera failed or is waiting out its backoff, or the frame's processing faulted).
  bool step();
  // When the next step() is due on the loop's clock: at once while frames come (step() waits for the
  // camera itself); while the camera is down, the next gimbal service or camera retry.
  [[nodiscard]] MonoTime next_step_at() const;
  [[nodiscard]] std::chrono::nanoseconds until_next_step() const { return next_step_at() - clock_.now(); }

  // For tests: the tracker phase and the last command.
  [[nodiscard]] const gimbal::Setpoint& last_setpoint() const { return last_setpoint_; }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }
  [[nodiscard]] const FrameRing& ring() const { return ring_; }  // frame-loop thread only

 private:
  bool step_once();
  [[nodiscard]] expected<camera::Frame, camera::CameraError> read_camera();
  [[nodiscard]] std::deque<LoopRequest> take_requests();
  void serve_without_frame(std::deque<LoopRequest> batch);
  void step_with_frame(const camera::Frame& frame, std::deque<LoopRequest>& batch);
  void on_fault(std::string_view what);
  void apply(LoopRequest& request, const camera::Frame* current);
  void apply_selection(const SelectRequest& r, const camera::Frame& current);
  void apply_track_command(const TrackCommandRequest& r, const camera::Frame& current);
  void apply_template(const TemplateRequest& r, const camera::Frame* current);
  bool start_placed(const cv::Mat& patch, const TemplatePlacement& at, const camera::Frame& current, TemplateSource source);
  bool start_on_frame(const cv::Mat& image, const cv::Rect& box, MonoTime capture, TemplateSource source);
  // `detail`: said after the size in the "template accepted" event (how a placed template is searched).
  void adopt(tracking::Tracker fresh, TemplateSource source, cv::Size size, std::string_view detail = {});
  void track(const camera::Frame& frame, const gimbal::Attitude& att_at_capture);
  void command_gimbal(const camera::Frame* frame, const gimbal::Attitude& att_at_capture);
  [[nodiscard]] gimbal::ControlOutput tracker_output(const camera::Frame* frame, const gimbal::Attitude& att_at_capture,
                                                     const gimbal::Attitude& att_now, MonoTime now);
  [[nodiscard]] gimbal::Setpoint manual_setpoint(const ManualOutput& mo, const gimbal::Attitude& att_now, MonoTime now);
  void ask_manager(bool tracking, const camera::Frame* frame, const gimbal::Attitude& att_at_capture,
                   const gimbal::Attitude& att_now, MonoTime now);
  void sample_frame(const camera::Frame& frame);
  void offer_video(const camera::Frame& frame);
  void emit(LoopEvent e) {
    if (on_event_) on_event_(std::move(e));
  }
  void publish(const camera::Frame* frame);
  [[nodiscard]] double t_s(MonoTime t) const { return seconds_between(epoch_, t); }
  [[nodiscard]] cv::Point2d image_shift(const gimbal::Attitude& from, const gimbal::Attitude& to) const;

  FrameLoopSettings settings_;
  camera::Camera& camera_;
  gimbal::GimbalDriver& driver_;
  const Clock& clock_;
  LoopStats& stats_;
  EventSink on_event_;
  MonoTime epoch_;

  mutable std::mutex requests_mutex_;
  std::deque<LoopRequest> requests_;
  mutable std::mutex snapshot_mutex_;
  LoopSnapshot snapshot_;
  std::atomic<std::int64_t> frame_interval_us_{1'000'000};
  video::FrameSink* video_ = nullptr;

  tracking::Tracker tracker_;
  bool tracker_ready_ = false;        // init succeeded; update() may run
  std::optional<tracking::TrackResult> last_result_;
  gimbal::ControlLaw law_;
  gimbal::CameraModel camera_model_;
  FrameRing ring_;
  FrameHistory history_;
  ModeLogic mode_;
  ManualControl manual_;
  std::deque<SelectRequest> pending_selections_;  // wait for a frame
  std::optional<gimbal::Attitude> last_capture_attitude_;
  std::optional<MonoTime> last_frame_sent_;
  std::optional<MonoTime> last_capture_;
  CameraBackoff camera_backoff_;
  bool fault_reported_ = false;       // this run of faults has been reported
  std::uint64_t faults_ = 0;
  bool gimbal_unhealthy_ = false;
  bool asking_manager_ = false;  // ask_manager: requests are going to the manager (a stop is owed when tracking ends)
  double fps_smoothed_ = 0.0;
  double last_latency_ms_ = 0.0;
  gimbal::Setpoint last_setpoint_{};
  std::uint64_t frames_ = 0;
};

// Runs a FrameLoop on its own thread until stopped, sleeping until its next step is due; the owner
// (main) stops and joins it.
class FrameLoopThread {
 public:
  explicit FrameLoopThread(FrameLoop& loop);
  ~FrameLoopThread();  // requests stop and joins
  FrameLoopThread(const FrameLoopThread&) = delete;
  FrameLoopThread& operator=(const FrameLoopThread&) = delete;
  void stop();         // request stop and join; idempotent

 private:
  FrameLoop& loop_;
  std::jthread thread_;
};

}  // namespace skytrack::payload
