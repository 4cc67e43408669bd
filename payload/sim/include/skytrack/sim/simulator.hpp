#pragma once
// The simulated world: a ground map, a target driving a closed path, look-alike decoys, an aircraft
// at an altitude and a gimbal camera looking where the pointing says. render() is a pure function of
// (config, seed, frame index, time, pointing): the same inputs give the same pixels.
//
// Camera model: an ideal pinhole (perspective), so the flat ground maps to the image through one
// homography H = K * R^T * [e1 e2 -A] (A = the aircraft position, z down); the map, the target, the
// decoys and the cloud are each drawn by warping their image through their own homography.
// Gimbal: at pan = tilt = 0 the camera looks straight down (nadir), image right = world +x, image
// down = world +y. Pan (outer axis, about the camera y axis) > 0 swings the view to the right
// (toward image +x); tilt (inner axis, about the camera x axis) > 0 swings it up (toward image -y).
// This matches skytrack::gimbal's "pan positive right, tilt positive up".
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <skytrack/shared/expected.hpp>
#include <skytrack/sim/config.hpp>
#include <string>
#include <vector>

namespace skytrack::sim {

struct GimbalAngles {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

// What was true when a frame was rendered. Pixel coordinates as OpenCV's: x right, y down, the
// top-left pixel's centre at (0, 0); the optical axis (principal point) is at (width/2, height/2).
struct GroundTruth {
  std::uint64_t frame_index = 0;
  double time_s = 0.0;
  cv::Point2d target_centre_px;     // where the target's centre projects (may lie outside the image)
  cv::Rect2d target_box_px;         // bounding box of the target's projected outline (not clipped)
  bool in_view = false;             // the centre lies inside the image
  bool occluded = false;            // an occluder covers the target now
  bool visible = false;             // in_view && !occluded
  double target_heading_rad = 0.0;  // world frame, see config.hpp
  double target_speed_mps = 0.0;
  cv::Point2d target_ground_m;  // world position of the target's centre
  GimbalAngles gimbal;          // the pointing this frame was rendered with (after clamping)
  GimbalAngles centring;        // the pointing that would put the target's centre at the image centre
  double illumination_gain = 1.0;
  double illumination_offset = 0.0;
  bool blurred = false;  // a vibration burst is on
  bool dropped = false;  // the sensor dropped this frame (no image)
  std::vector<cv::Point2d> decoy_centres_px;
};

struct Rendered {
  cv::Mat image;  // CV_8UC3 BGR, camera.width_px x camera.height_px; empty when truth.dropped
  GroundTruth truth;
};

enum class SimErrc : std::uint8_t { bad_config, unreadable_ground_image, unreadable_target_image };
[[nodiscard]] std::string_view to_string(SimErrc e);

struct SimError {
  SimErrc code = SimErrc::bad_config;
  std::string detail;
  [[nodiscard]] std::string message() const { return std::string{to_string(code)} + ": " + detail; }
};

class Simulator {
 public:
  // Validates the config, loads or generates the map and the patches. The only step that reads files.
  [[nodiscard]] static expected<Simulator, SimError> create(const SimConfig& config);

  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  ~Simulator();

  // Frame `frame_index` seen at `time_s` with the given pointing. Angles beyond +-max_angle_rad()
  // are clamped (the truth records the ones used). Thread-compatible (const, no shared state).
  [[nodiscard]] Rendered render(std::uint64_t frame_index, double time_s, GimbalAngles pointing) const;

  // The truth alone (no pixels): cheap, for closed-loop checks and tests.
  [[nodiscard]] GroundTruth truth(std::uint64_t frame_index, double time_s, GimbalAngles pointing) const;

  // The pointing that centres the target at time_s.
  [[nodiscard]] GimbalAngles centring_angles(double time_s) const;

  [[nodiscard]] const SimConfig& config() const;
  [[nodiscard]] double focal_length_px() const;  // from camera.hfov_deg and width_px
  [[nodiscard]] double loop_period_s() const;    // time for one lap of the target's path
  [[nodiscard]] static constexpr double max_angle_rad() { return 1.2; }  // ~69 deg: keeps the horizon out

  // The unrotated target patch (BGR) and its alpha mask (CV_8UC1), as drawn on the ground.
  [[nodiscard]] const cv::Mat& target_patch() const;
  [[nodiscard]] const cv::Mat& target_mask() const;
  // The ground map in use (BGR), metres_per_pixel from the config.
  [[nodiscard]] const cv::Mat& ground_map() const;

 private:
  struct Impl;
  explicit Simulator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A stored template cut from the sim as the camera sees the target: the frame at time_s rendered
// with the centring pointing and no noise/blur/occluders/illumination drift, cropped to the target's
// box grown by margin_px. Write it with cv::imwrite to name it in an autonomous-mode config.
[[nodiscard]] cv::Mat snapshot_template(const SimConfig& config, double time_s, int margin_px,
                                        SimError* error = nullptr);

// One CSV line per frame for logs and e2e checks; header() names the columns.
struct TruthCsv {
  [[nodiscard]] static std::string header();
  [[nodiscard]] static std::string line(std::uint64_t frame_id, const GroundTruth& t);
};

}  // namespace skytrack::sim
