#include "skytrack/eval/runner.hpp"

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

std::string RunFailure::message() const { return std::string{to_string(code)} + ": " + detail; }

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

}  // namespace

expected<SequenceRun, RunFailure> run_sequence(const Sequence& sequence, const std::vector<std::string>& trackers,
                                               const RunOptions& options,
                                               const std::function<void(const Progress&)>& progress) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale) || !(options.fps > 0.0) || !std::isfinite(options.fps)) {
    return skytrack::unexpected(RunFailure{RunError::BadOptions, "scale and fps must be positive numbers"});
  }
  SequenceRun out;
  out.sequence = sequence.name;
  std::vector<std::unique_ptr<EvalTracker>> instances;
  for (const auto& name : trackers) {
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

  const std::size_t first = sequence.first_frame;
  std::size_t end = sequence.frame_paths.size();
  if (options.max_frames > 0) end = std::min(end, first + options.max_frames);
  const std::size_t total = end - first;
  const auto keep = snapshot_frames(first, end - 1, options.snapshots);
  std::size_t next_snapshot = 0;

  cv::Mat original;
  cv::Mat frame;
  for (std::size_t i = first; i < end; ++i) {
    const auto& path = sequence.frame_paths[i];
    original = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (original.empty()) {
      return skytrack::unexpected(RunFailure{RunError::UnreadableFrame, path.string() + " cannot be decoded"});
    }
    if (i == first) {
      out.original_size = original.size();
    } else if (original.size() != out.original_size) {
      return skytrack::unexpected(RunFailure{RunError::FrameSizeChanged,
                                             path.string() + " is " + std::to_string(original.cols) + "x" +
                                                 std::to_string(original.rows) + ", the first frame was " +
                                                 std::to_string(out.original_size.width) + "x" +
                                                 std::to_string(out.original_size.height)});
    }
    if (options.scale != 1.0) {
      cv::resize(original, frame, cv::Size{}, options.scale, options.scale,
                 options.scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    } else {
      frame = original;
    }
    // Integer pixel sizes make the true scale differ slightly from the requested one.
    const double sx = static_cast<double>(frame.cols) / original.cols;
    const double sy = static_cast<double>(frame.rows) / original.rows;
    const double t_s = static_cast<double>(i) / options.fps;
    const auto& truth = sequence.truth[i];

    for (std::size_t k = 0; k < instances.size(); ++k) {
      TrackerRun& run = out.runs[k];
      FrameRecord& record = run.frames[i];
      record.scored = truth.scored;
      if (i == first) {
        // The OTB convention: the first frame counts, with the box the tracker was given.
        const cv::Rect box = init_box(truth.box, options.scale, frame.size());
        if (auto ok = instances[k]->init(frame, box, t_s); !ok) {
          run.init_failed = true;
          run.first_error = ok.error().message();
          continue;
        }
        record.reported = true;
        record.box = cv::Rect2d{box.x / sx, box.y / sy, box.width / sx, box.height / sy};
        continue;
      }
      if (run.init_failed) continue;
      const double start = now_ms(options.thread_cpu_time);
      auto result = instances[k]->update(frame, t_s);
      run.update_ms.push_back(now_ms(options.thread_cpu_time) - start);
      if (!result) {
        if (run.update_errors++ == 0) run.first_error = "frame " + std::to_string(i + 1) + ": " + result.error().message();
        continue;
      }
      if (const auto& box = *result; box && box->width > 0.0 && box->height > 0.0 && std::isfinite(box->x) &&
                                     std::isfinite(box->y) && std::isfinite(box->width) && std::isfinite(box->height)) {
        record.reported = true;
        record.box = cv::Rect2d{box->x / sx, box->y / sy, box->width / sx, box->height / sy};
      }
    }

    if (next_snapshot < keep.size() && keep[next_snapshot] == i) {
      Snapshot snap;
      snap.frame_index = i;
      snap.image = original.clone();
      if (truth.scored) snap.truth = truth.box;
      for (const auto& run : out.runs) {
        const auto& r = run.frames[i];
        snap.boxes.push_back(r.reported ? std::optional<cv::Rect2d>{r.box} : std::nullopt);
      }
      out.snapshots.push_back(std::move(snap));
      ++next_snapshot;
    }
    if (progress) progress(Progress{sequence.name, i - first + 1, total, out.runs});
  }
  return out;
}

}  // namespace skytrack::eval
