#pragma once
// One shape for every tracker the evaluation runs: ours (the presets of skytrack::tracking) and
// OpenCV's (CSRT, KCF, MIL, legacy MOSSE from opencv_contrib 4.6). Each adapter turns its tracker's
// way of saying "nothing this frame" and its failures (OpenCV throws cv::Exception on some inputs)
// into values, so the frame loop never sees an exception.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "skytrack/eval/failure.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

enum class TrackerError {
  UnknownName,   // not in known_trackers()
  InitFailed,    // the tracker refused the first frame or box
  UpdateFailed,  // an error value or exception on one frame (counted, scored as a miss)
};
[[nodiscard]] std::string_view to_string(TrackerError error);

using TrackerFailure = Failure<TrackerError>;

class EvalTracker {
 public:
  virtual ~EvalTracker() = default;
  // `frame` is BGR 8-bit; `box` in its pixels; `t_s` the frame's capture time in seconds.
  [[nodiscard]] virtual expected<void, TrackerFailure> init(const cv::Mat& frame, const cv::Rect& box,
                                                            double t_s) = 0;
  // The tracked box in frame pixels, or nullopt when the tracker reports nothing this frame.
  [[nodiscard]] virtual expected<std::optional<cv::Rect2d>, TrackerFailure> update(const cv::Mat& frame,
                                                                                   double t_s) = 0;
};

struct TrackerSpec {
  std::string name;         // what --trackers takes, e.g. "csrt", "skytrack", "skytrack-no-pyramid"
  std::string description;  // one line for --list-trackers
  std::function<std::unique_ptr<EvalTracker>()> make;
};

// Every tracker this build can run: our presets first, then OpenCV's.
[[nodiscard]] std::vector<TrackerSpec> known_trackers();
// A known name, or a skytrack preset with Params fields set: "skytrack:kalman_sigma=4:lost_after_misses=20".
[[nodiscard]] expected<std::unique_ptr<EvalTracker>, TrackerFailure> make_tracker(std::string_view name);
// The Params fields a preset name may set, comma-separated.
[[nodiscard]] std::string overridable_fields();
// The names of known_trackers(), comma-separated, for messages.
[[nodiscard]] std::string known_tracker_names();

}  // namespace skytrack::eval
