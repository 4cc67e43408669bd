#pragma once
// A mission file: a list of steps the ground station runs with no operator (cron, CI, tests).
//
//   name: demo
//   steps:
//     - wait_for_payload: {timeout_s: 30}
//     - upload_template: {path: templates/car.png}          # relative to the mission file
//     - wait_for_state: {state: TRACKING, timeout_s: 20}
//     - hold: {duration_s: 20}
//     - assert_telemetry: {max_error_px: 40, min_percent: 80}
//
// The whole file is parsed (the one config reader, skytrack/shared/config.hpp) and validated before
// anything is sent; every error is "file:line: steps[N].kind.field: problem". Each step is a plain struct
// whose validate() names its bad fields (relative to the step). Time fields end in _s, angles in _deg,
// rates are normalised [-1, 1].
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "skytrack/shared/config.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::gcs {

struct WaitForPayload {
  double timeout_s = 30.0;
  [[nodiscard]] FieldErrors validate() const;
};
struct UploadTemplate {
  std::filesystem::path path;  // resolved against the mission file's folder
  double timeout_s = 60.0;
  [[nodiscard]] FieldErrors validate() const;
};
// A rectangle in the pixels of a received frame. centre_box: a w x h box at the frame's centre.
struct Select {
  bool centre_box = false;
  int x = 0, y = 0, w = 0, h = 0;
  double timeout_s = 20.0;  // to wait for a frame to select in
  [[nodiscard]] FieldErrors validate() const;
};
// Standard camera tracking commands: a normalised point (TRACK_POINT) or rectangle (TRACK_RECTANGLE).
struct StartTracking {
  std::optional<std::array<double, 2>> point;      // x, y in [0, 1]
  double radius = 0.05;                            // of image width, with point
  std::optional<std::array<double, 4>> rectangle;  // x1, y1, x2, y2 in [0, 1]
  double timeout_s = 10.0;                         // until acknowledged
  [[nodiscard]] FieldErrors validate() const;
};
struct StopTracking {
  double timeout_s = 10.0;
  [[nodiscard]] FieldErrors validate() const;
};
// Angles (DO_GIMBAL_MANAGER_PITCHYAW, acknowledged) or normalised rates streamed for duration_s.
struct PointGimbal {
  std::optional<double> pitch_deg, yaw_deg;
  std::optional<double> pitch_rate, yaw_rate;
  double duration_s = 0.0;  // rates: how long to stream; angles: time allowed to settle (0 = don't wait)
  double timeout_s = 10.0;
  [[nodiscard]] FieldErrors validate() const;
};
struct SetParam {
  std::string name;  // <= 16 characters (PARAM_SET param_id)
  double value = 0.0;
  double timeout_s = 10.0;
  [[nodiscard]] FieldErrors validate() const;
};
struct WaitForState {
  std::string state;  // IDLE ACQUIRING TRACKING COASTING LOST
  double timeout_s = 30.0;
  [[nodiscard]] FieldErrors validate() const;
};
struct Hold {
  double duration_s = 10.0;
  [[nodiscard]] FieldErrors validate() const;
};
// Over the last hold: the share of tracker-status samples with the target within max_error_px of the
// image centre (samples while not tracking count as misses) must be at least min_percent.
struct AssertTelemetry {
  double max_error_px = 40.0;
  double min_percent = 80.0;
  int min_samples = 5;
  [[nodiscard]] FieldErrors validate() const;
};

using StepAction = std::variant<WaitForPayload, UploadTemplate, Select, StartTracking, StopTracking,
                                PointGimbal, SetParam, WaitForState, Hold, AssertTelemetry>;

struct Step {
  StepAction action;
  int line = 0;      // 1-based line of the step in the file
  std::string kind;  // the step's key, e.g. "wait_for_state"
  [[nodiscard]] std::string describe() const;  // "step 3 (line 9, wait_for_state TRACKING)"-style text
};

struct Mission {
  std::string name;
  std::filesystem::path source;
  std::vector<Step> steps;
};

[[nodiscard]] std::vector<std::string_view> known_step_kinds();
[[nodiscard]] std::vector<std::string_view> known_tracker_states();

// Reads, parses and validates a mission file (including that referenced files exist): every problem,
// in file order.
[[nodiscard]] expected<Mission, config::ConfigErrors> load_mission(const std::filesystem::path& file);
// Same, from text (paths resolve against base_dir); `file` only names the source in errors.
[[nodiscard]] expected<Mission, config::ConfigErrors> parse_mission(const std::string& text,
                                                                    const std::filesystem::path& file,
                                                                    const std::filesystem::path& base_dir);

}  // namespace skytrack::gcs
