#include "skytrack/eval/runner.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "skytrack/eval/trackers.hpp"

namespace skytrack::eval {

std::string_view to_string(RunError error) {
  switch (error) {
    case RunError::UnknownTracker: return "unknown tracker";
    case RunError::UnreadableFrame: return "unreadable frame";
    case RunError::FrameSizeChanged: return "frame size changed";
    case RunError::BadOptions: return "bad options";
  }
  return "?";
}

namespace {

cv::Rect2d scaled(const cv::Rect2d& r, double s) { return cv::Rect2d{r.x * s, r.y * s, r.width * s, r.height * s}; }

// The init box in scaled-frame pixels, rounded to whole pixels and clipped to the frame.
cv::Rect init_box(const cv::Rect2d& truth, double scale, cv::Size frame) {
  const cv::Rect2d s = scaled(truth, scale);
  cv::Rect box{static_cast<int>(std::lround(s.x)), static_cast<int>(std::lround(s.y)),
               std::max(1, static_cast<int>(std::lround(s.width))), std::max(1, static_cast<int>(std::lround(s.height)))};
  return box & cv::Rect{cv::Point{0, 0}, frame};
}

// Milliseconds of the chosen clock (only differences mean anything).
double now_ms(bool thread_cpu_time) {
  if (thread_cpu_time) {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::size_t> snapshot_frames(std::size_t first, std::size_t last, std::size_t count) {
  std::vector<std::size_t> frames;
  if (count == 0 || last < first) return frames;
  for (std::size_t k = 1; k <= count; ++k) {
    const std::size_t f = first + (last - first) * k / count;
    if (frames.empty() || frames.back() != f) frames.push_back(f);
  }
  return frames;
}

using Trackers = std::vector<std::unique_ptr<EvalTracker>>;

// One tracker per name, with its TrackerRun in `out` (every frame unscored until it is run).
expected<Trackers, RunFailure> make_trackers(const Sequence& sequence, const std::vector<std::string>& names,
                                             SequenceRun& out) {
  Trackers instances;
  for (const auto& name : names) {
    auto made = make_tracker(name);
    if (!made) return skytrack::unexpected(RunFailure{RunError::UnknownTracker, made.error().message()});
    instances.push_back(std::move(*made));
    TrackerRun run;
    run.tracker = name;
    run.frames.resize(sequence.frame_paths.size());
    for (std::size_t i = 0; i < sequence.truth.size(); ++i) {
      run.frames[i].scored = false;  // frames before the start, or past max_frames, are not scored
      run.frames[i].truth = sequence.truth[i].box;
    }
    out.runs.push_back(std::move(run));
  }
  return instances;
}

// Frame `path` decoded, the same size as the first (whose size it sets when `first`).
expected<cv::Mat, RunFailure> read_frame(const std::filesystem::path& path, bool first, cv::Size& original_size) {
  cv::Mat original = cv::imread(path.string(), cv::IMREAD_COLOR);
  if (original.empty()) {
    return skytrack::unexpected(RunFailure{RunError::UnreadableFrame, path.string() + " cannot be decoded"});
  }
  if (first) {
    original_size = original.size();
  } else if (original.size() != original_size) {
    return skytrack::unexpected(RunFailure{RunError::FrameSizeChanged,
                                           path.string() + " is " + std::to_string(original.cols) + "x" +
                                               std::to_string(original.rows) + ", the first frame was " +
                                               std::to_string(original_size.width) + "x" +
                                               std::to_string(original_size.height)});
  }
  return original;
}

void resize_to(const cv::Mat& original, double scale, cv::Mat& frame) {
  if (scale != 1.0) {
    cv::resize(original, frame, cv::Size{}, scale, scale, scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
  } else {
    frame = original;
  }
}

// One scaled frame as the trackers see it, and how to take their boxes back to original pixels.
struct ScaledFrame {
  const cv::Mat& image;
  double sx = 1.0;  // integer pixel sizes make the true scale differ slightly from the requested one
  double sy = 1.0;
  double t_s = 0.0;
  [[nodiscard]] cv::Rect2d to_original(const cv::Rect2d& b) const {
    return cv::Rect2d{b.x / sx, b.y / sy, b.width / sx, b.height / sy};
  }
};

// The OTB convention: the first frame counts, with the box the tracker was given.
void init_tracker(EvalTracker& tracker, TrackerRun& run, FrameRecord& record, const ScaledFrame& f,
                  const cv::Rect2d& truth_box, double scale) {
  const cv::Rect box = init_box(truth_box, scale, f.image.size());
  if (auto ok = tracker.init(f.image, box, f.t_s); !ok) {
    run.init_failed = true;
    run.first_error = ok.error().message();
    return;
  }
  record.reported = true;
  record.box = f.to_original(cv::Rect2d{box});
}

// One update, timed; a box is recorded only when it is a real one (positive, finite).
void update_tracker(EvalTracker& tracker, TrackerRun& run, FrameRecord& record, const ScaledFrame& f,
                    std::size_t frame_index, bool thread_cpu_time) {
  const double start = now_ms(thread_cpu_time);
  auto result = tracker.update(f.image, f.t_s);
  run.update_ms.push_back(now_ms(thread_cpu_time) - start);
  if (!result) {
    if (run.update_errors++ == 0) {
      run.first_error = "frame " + std::to_string(frame_index + 1) + ": " + result.error().message();
    }
    return;
  }
  if (const auto& box = *result; box && box->width > 0.0 && box->height > 0.0 && std::isfinite(box->x) &&
                                 std::isfinite(box->y) && std::isfinite(box->width) && std::isfinite(box->height)) {
    record.reported = true;
    record.box = f.to_original(*box);
  }
}

Snapshot snapshot(std::size_t i, const cv::Mat& original, const GroundTruthFrame& truth,
                  const std::vector<TrackerRun>& runs) {
  Snapshot snap;
  snap.frame_index = i;
  snap.image = original.clone();
  if (truth.scored) snap.truth = truth.box;
  for (const auto& run : runs) {
    const auto& r = run.frames[i];
    snap.boxes.push_back(r.reported ? std::optional<cv::Rect2d>{r.box} : std::nullopt);
  }
  return snap;
}

// RunOptions::occlude_frames: the box (original px), grown by half its size, filled with the frame's mean.
void occlude(cv::Mat& frame, const cv::Rect2d& box, double sx, double sy) {
  const cv::Rect2d grown(box.x - 0.25 * box.width, box.y - 0.25 * box.height, 1.5 * box.width, 1.5 * box.height);
  const cv::Rect scaled = cv::Rect(cv::Rect2d(grown.x * sx, grown.y * sy, grown.width * sx, grown.height * sy)) &
                          cv::Rect(0, 0, frame.cols, frame.rows);
  if (scaled.area() > 0) frame(scaled).setTo(cv::mean(frame));
}

}  // namespace

expected<SequenceRun, RunFailure> run_sequence(const Sequence& sequence, const std::vector<std::string>& trackers,
                                               const RunOptions& options,
                                               const std::function<void(const Progress&)>& progress) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale) || !(options.fps > 0.0) || !std::isfinite(options.fps)) {
    return skytrack::unexpected(RunFailure{RunError::BadOptions, "scale and fps must be positive numbers"});
  }
  SequenceRun out;
  out.sequence = sequence.name;
  auto instances = make_trackers(sequence, trackers, out);
  if (!instances) return skytrack::unexpected(instances.error());

  const std::size_t first = sequence.first_frame;
  std::size_t end = sequence.frame_paths.size();
  if (options.max_frames > 0) end = std::min(end, first + options.max_frames);
  const std::size_t total = end - first;
  const auto keep = snapshot_frames(first, end - 1, options.snapshots);
  std::size_t next_snapshot = 0;

  const std::size_t occluded_from = first + static_cast<std::size_t>(std::clamp(options.occlude_at, 0.0, 1.0) * total);
  cv::Mat frame;
  for (std::size_t i = first; i < end; ++i) {
    const auto original = read_frame(sequence.frame_paths[i], i == first, out.original_size);
    if (!original) return skytrack::unexpected(original.error());
    resize_to(*original, options.scale, frame);
    const ScaledFrame f{frame, static_cast<double>(frame.cols) / original->cols,
                        static_cast<double>(frame.rows) / original->rows, static_cast<double>(i) / options.fps};
    const auto& truth = sequence.truth[i];
    const bool occluded = i != first && i >= occluded_from && i < occluded_from + options.occlude_frames;
    if (occluded && truth.scored) occlude(frame, truth.box, f.sx, f.sy);
    for (std::size_t k = 0; k < instances->size(); ++k) {
      TrackerRun& run = out.runs[k];
      FrameRecord& record = run.frames[i];
      record.scored = truth.scored && !occluded;
      if (i == first) {
        init_tracker(*(*instances)[k], run, record, f, truth.box, options.scale);
      } else if (!run.init_failed) {
        update_tracker(*(*instances)[k], run, record, f, i, options.thread_cpu_time);
      }
    }
    if (next_snapshot < keep.size() && keep[next_snapshot] == i) {
      out.snapshots.push_back(snapshot(i, *original, truth, out.runs));
      ++next_snapshot;
    }
    if (progress) progress(Progress{sequence.name, i - first + 1, total, out.runs});
  }
  return out;
}

}  // namespace skytrack::eval
