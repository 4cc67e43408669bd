#pragma once
// The tracking control law: pure math, no I/O (STYLE.md 5, 10).
//
//  pixel error (target − image centre)                     paper II.D: "distance … converted to
//    → angle error  e = atan(Δx / f), atan(−Δy / f)                     motor count"
//      f = (width / 2) / tan(hfov / 2) px, the same f for tilt (square pixels)
//    → latency compensation  e −= θ(now) − θ(capture)      (the image motion the gimbal caused
//                                                            after the frame was taken)
//    → rate  ω = kp·e + kd·ė(low-passed) + ff·ω_target      (PD + feed-forward; P and D are zero
//                                                            inside the deadband)
//      ω_target = d/dt atan(x/f) from the tracker's velocity (+ the gimbal rate when that velocity
//                 is raw image velocity, which includes the gimbal's own motion)
//    → |ω| ≤ max rate, |Δω| ≤ max accel · dt                 (rate limit and slew limit)
//    → soft stops: toward a stop ω ≤ a·(√(L² + 2d/a) − L), d the distance to (stop − margin), L the
//      reaction time (frame period + command/measurement delays): the axis, still moving for L at
//      ω and then braking at a, comes to rest before the hard stop
//    → counts = angle / encoder resolution (100 µrad per count by default, paper III.B)
//
// Sign conventions: image x grows right, y grows down, the centre is (width/2, height/2); pan is
// positive right, tilt positive up. The predicted image motion the commanded rates will cause is
// exposed for the tracker's ego-motion hint.
#include <array>
#include <cstdint>
#include <optional>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/types.hpp>
#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal {

struct CameraModel {
  int width_px = 640;
  int height_px = 480;
  double hfov_rad = 1.0471975511965976;  // 60°
  [[nodiscard]] double focal_px() const;  // (width/2) / tan(hfov/2)
  [[nodiscard]] FieldErrors validate() const;  // every bad field: width_px, height_px, hfov_rad
};

struct PixelPoint {
  double x_px = 0.0;
  double y_px = 0.0;
};
struct PixelVelocity {
  double vx_pxs = 0.0;
  double vy_pxs = 0.0;
};

// The tunables; the payload exposes each as a MAVLink parameter (params.hpp). Flags are doubles
// (0 or 1) so the whole table is uniform with MAVLink's float parameters.
struct ControlParams {
  double kp_per_s = 3.0;          // rad/s of rate per rad of error
  double kd_s = 0.05;             // rad/s of rate per rad/s of error rate (seconds)
  double d_cutoff_hz = 5.0;       // first-order low-pass on the error derivative
  double deadband_px = 1.5;       // no P/D correction while |error| is below this (pixels)
  double max_rate_rads = 1.5;     // the law's cap; the axis' own max rate caps it too
  double max_accel_rads2 = 8.0;   // slew limit of the commanded rate
  double ff_gain = 1.0;           // feed-forward of the target's angular velocity; 0 = off
  double ff_raw_image = 1.0;      // 1: the velocity given includes the gimbal's motion (add the gimbal rate)
  double latency_comp = 1.0;      // 1: remove the gimbal motion since capture from the error
  double soft_margin_rad = 0.035; // soft stop this far inside each hard stop
  double stop_lead_s = 0.1;       // reaction time the soft stop allows for: frame period + delays
  double manual_rate_rads = 1.0;  // joystick full deflection
  double manual_timeout_s = 0.5;  // a joystick setpoint older than this means zero rate
  double angle_output = 0.0;      // 1: angle setpoints (current + error); 0: rate setpoints
  // Every field outside its range in the parameter table (params.hpp), named by its parameter ("GMB_KP").
  [[nodiscard]] FieldErrors validate() const;
};

struct TrackInput {
  PixelPoint target_px;                          // the target's position in the captured frame
  std::optional<PixelVelocity> velocity_pxs;     // the tracker's (Kalman) velocity estimate
  MonoTime capture_time{};
  std::optional<Attitude> attitude_at_capture;   // where the gimbal pointed when the frame was taken
};

// Normalised joystick deflection, −1…1 per axis (+ = right / up), stamped when received.
struct ManualInput {
  double pan = 0.0;
  double tilt = 0.0;
  MonoTime stamp{};
};

struct AxisOutput {
  double error_rad = 0.0;          // after latency compensation
  std::int32_t error_counts = 0;
  double target_rad = 0.0;         // current angle + error, within the soft stops
  std::int32_t target_counts = 0;
  double rate_rads = 0.0;          // the commanded rate (also computed in angle-output mode)
  bool in_deadband = false;
  bool at_soft_stop = false;       // the rate was cut by a soft stop
};

struct ControlOutput {
  Setpoint setpoint;
  std::array<AxisOutput, kAxisCount> axis{};
  // Image motion (px/s, at the image centre) that the commanded rates will cause: the ego-motion
  // hint for the tracker's prediction.
  PixelVelocity predicted_image_velocity_pxs;
  bool manual_expired = false;     // the joystick setpoint was older than manual_timeout_s
  [[nodiscard]] PixelPoint predicted_shift_px(double dt_s) const {
    return {predicted_image_velocity_pxs.vx_pxs * dt_s, predicted_image_velocity_pxs.vy_pxs * dt_s};
  }
  [[nodiscard]] const AxisOutput& operator[](Axis a) const { return axis[index(a)]; }
};

// Pure conversions.
[[nodiscard]] std::array<double, kAxisCount> pixel_to_angle_error(const CameraModel& cam, PixelPoint p);
[[nodiscard]] std::int32_t angle_to_counts(double rad, double rad_per_count);
[[nodiscard]] PixelVelocity image_velocity_from_rates(const CameraModel& cam, double pan_rads, double tilt_rads);

class ControlLaw {
 public:
  // `caps` gives the axis limits and encoder resolution (the driver's capabilities()).
  ControlLaw(ControlParams params, CameraModel camera, Capabilities caps);

  // One tracking step for a target seen in a frame; `now_att` is the latest measured attitude.
  [[nodiscard]] ControlOutput track(const TrackInput& in, const Attitude& now_att, MonoTime now);
  // Joystick rates with the watchdog.
  [[nodiscard]] ControlOutput manual(const ManualInput& in, const Attitude& now_att, MonoTime now);
  // No target and no joystick: brake to zero rate within the slew limit.
  [[nodiscard]] ControlOutput hold(const Attitude& now_att, MonoTime now);
  // Forgets the derivative and slew history (new target, mode change).
  void reset();

  [[nodiscard]] ControlParams& params() { return params_; }
  [[nodiscard]] const ControlParams& params() const { return params_; }
  [[nodiscard]] const CameraModel& camera() const { return camera_; }
  void set_camera(const CameraModel& camera);

 private:
  ControlOutput finish(std::array<double, kAxisCount> rates, std::array<double, kAxisCount> errors,
                       std::array<bool, kAxisCount> deadband, const Attitude& now_att, MonoTime now,
                       bool angle_setpoints);
  [[nodiscard]] double step_dt(MonoTime now) const;

  ControlParams params_;
  CameraModel camera_;
  Capabilities caps_;
  double focal_px_;
  std::array<double, kAxisCount> last_rate_{};
  std::array<double, kAxisCount> last_error_{};
  std::array<double, kAxisCount> d_error_{};
  std::optional<MonoTime> last_time_;
  std::optional<MonoTime> last_track_time_;
};

}  // namespace skytrack::gimbal
