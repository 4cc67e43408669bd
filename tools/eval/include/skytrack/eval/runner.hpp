#pragma once
// Runs several trackers side by side over one sequence, in lock-step: every frame is decoded once
// (and scaled once by RunOptions::scale), then handed to each tracker in turn, so all of them see the
// same pixels while only one frame is held in memory. Each tracker is initialised from the first
// scored ground-truth box; only its update() call is timed: wall time (steady_clock), or the calling
// thread's CPU time (RunOptions::thread_cpu_time: on a shared machine, other processes' load does not
// count; fair only when the trackers run on the calling thread, i.e. with cv::setNumThreads(1)).
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "skytrack/eval/dataset.hpp"
#include "skytrack/eval/failure.hpp"
#include "skytrack/eval/metrics.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

struct RunOptions {
  double scale = 1.0;            // frames (and the init box) are resized by this before tracking
  double fps = 30.0;             // t_s = frame index / fps is what trackers are given
  std::size_t max_frames = 0;    // stop after this many frames from the first scored one (0 = all)
  std::size_t snapshots = 4;     // frames kept, with every tracker's box, for annotated pictures
  bool thread_cpu_time = false;  // time update() by CLOCK_THREAD_CPUTIME_ID instead of steady_clock
  // A synthetic occluder: from occlude_at (a fraction of the evaluated frames) on, occlude_frames frames
  // have the truth box, grown by half its size, filled flat with the frame's mean; those frames are unscored
  // (as UAV123 leaves its target-absent frames). It tests losing the target and finding it again.
  std::size_t occlude_frames = 0;
  double occlude_at = 0.5;
};

struct TrackerRun {
  std::string tracker;
  std::vector<FrameRecord> frames;  // one per frame of the sequence, boxes in original pixels
  std::vector<double> update_ms;    // one per update() call
  std::size_t update_errors = 0;    // error values / exceptions from update() (scored as misses)
  std::string first_error;          // the first of them, or the init failure, for the log
  bool init_failed = false;         // then every frame is a miss
};

struct Snapshot {
  std::size_t frame_index = 0;
  cv::Mat image;                               // the original frame (BGR)
  std::optional<cv::Rect2d> truth;             // when scored
  std::vector<std::optional<cv::Rect2d>> boxes;  // per tracker, in TrackerRun order, original pixels
};

struct SequenceRun {
  std::string sequence;
  cv::Size original_size;
  std::vector<TrackerRun> runs;  // in the order of the tracker names given
  std::vector<Snapshot> snapshots;
};

enum class RunError { UnknownTracker, UnreadableFrame, FrameSizeChanged, BadOptions };
[[nodiscard]] std::string_view to_string(RunError error);

using RunFailure = Failure<RunError>;

struct Progress {
  const std::string& sequence;
  std::size_t frames_done;   // from the first scored frame
  std::size_t frames_total;
  const std::vector<TrackerRun>& runs;  // so far
};

[[nodiscard]] expected<SequenceRun, RunFailure> run_sequence(const Sequence& sequence,
                                                             const std::vector<std::string>& trackers,
                                                             const RunOptions& options,
                                                             const std::function<void(const Progress&)>& progress);

}  // namespace skytrack::eval
