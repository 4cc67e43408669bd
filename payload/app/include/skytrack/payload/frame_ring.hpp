#pragma once
// Recent full-resolution frames by id, so a selection the operator made on a frame that took a
// second to reach the ground is cut from that very frame (DESIGN.md "The protocol": only the frame id
// and a rectangle cross the slow link), then searched for in the current frame with a window that
// grows with the selection's age.
//
// Bounded by time and by bytes, never by a count (a count is 977 MB at 1000 frames of 640x480 BGR, and
// unbounded for a large camera):
//   - every frame is kept recent_s (a selection may name any frame id the ground heard of);
//   - frames sent to the ground (mark_sampled: the only ones an operator can draw a box on) are kept
//     keep_s, since the operator is slow and the sampled frame is already seconds old when shown;
//   - whatever the times, the images never hold more than max_bytes: the oldest go first, and a frame
//     alone larger than that is not kept (main refuses such a camera at start-up: ring_fits()).
// FrameHistory keeps what is small (id, capture time, gimbal attitude) much longer, so a template that
// comes back from the ground for a frame the ring no longer has can still be placed where it was.
//
// Owned and used by the frame-loop thread only (no locking). Images are cv::Mat headers sharing the
// camera's buffer, so keeping a frame costs no copy as long as the camera does not reuse it; the byte
// count is that of the image either way.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core.hpp>

#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/expected.hpp>

namespace skytrack::payload {

struct BufferedFrame {
  std::uint64_t id = 0;
  MonoTime capture_time{};
  cv::Mat image;                  // full resolution, as captured (grey or BGR)
  double pan_rad = 0.0;           // gimbal attitude when it was captured, for the image shift since
  double tilt_rad = 0.0;
  bool sampled = false;           // sent to the ground (kept keep_s, not recent_s)
};

struct FrameRingLimits {
  double keep_s = 30.0;                      // frames sent to the ground
  double recent_s = 1.0;                     // every frame
  std::size_t max_bytes = std::size_t{64} << 20;  // the images, all together
};

// Whether one camera frame of width x height (3 bytes per pixel, the most a camera here delivers) fits
// the ring; else the message names the limit and the sizes.
[[nodiscard]] std::optional<std::string> ring_refusal(const FrameRingLimits& limits, int width_px, int height_px);

class FrameRing {
 public:
  explicit FrameRing(FrameRingLimits limits);
  // Adds the frame, then forgets what is past its time and, oldest first, what is over max_bytes.
  void push(BufferedFrame frame);
  void mark_sampled(std::uint64_t id);
  [[nodiscard]] std::optional<BufferedFrame> find(std::uint64_t id) const;
  [[nodiscard]] std::optional<BufferedFrame> newest() const;
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  [[nodiscard]] std::size_t bytes() const { return bytes_; }
  [[nodiscard]] std::size_t high_water_bytes() const { return high_water_bytes_; }
  [[nodiscard]] std::uint64_t too_large() const { return too_large_; }  // frames not kept at all
  [[nodiscard]] const FrameRingLimits& limits() const { return limits_; }

 private:
  void forget(std::deque<BufferedFrame>::iterator it);

  FrameRingLimits limits_;
  std::deque<BufferedFrame> frames_;
  std::size_t bytes_ = 0;
  std::size_t high_water_bytes_ = 0;
  std::uint64_t too_large_ = 0;
};

// When and from where each recent frame was captured, for much longer than the images are kept.
struct FrameMeta {
  std::uint64_t id = 0;
  MonoTime capture_time{};
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};

class FrameHistory {
 public:
  static constexpr std::size_t kMaxEntries = 32768;  // ~18 min at 30 fps, 1 MiB
  void push(const FrameMeta& m);
  [[nodiscard]] std::optional<FrameMeta> find(std::uint64_t id) const;
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  std::deque<FrameMeta> entries_;
};

enum class SelectionError {
  unknown_frame,      // the id is not (or no longer) in the buffer
  outside_frame,      // the rectangle does not overlap the frame enough
  too_small,          // under min_side_px on a side after clipping
  too_large,          // larger than max_fraction of the frame on a side: not an object
  zero_variance,      // a flat patch cannot be matched by ZNCC
};
[[nodiscard]] std::string_view to_string(SelectionError e);

struct SelectionRules {
  int min_side_px = 8;
  double max_target_speed_px_s = 150.0;  // window growth per second of selection age
  int min_window_px = 32;                // margin around the box even for a fresh selection
  double min_stddev_grey = 2.0;          // below this the patch counts as flat
  double max_fraction = 0.8;             // of the frame's width / height
};

struct SelectionCut {
  cv::Mat patch;              // cut from the source frame (deep copy: it outlives the ring entry)
  cv::Rect box;               // where it was in the source frame (px, clipped)
  cv::Rect search_window;     // where to look for it in the current frame (px, clipped)
  double age_s = 0.0;         // source frame capture → now
};

// Where to look for a target boxed `age_s` ago in a frame of `current_size`: the box moved by
// `image_shift_px` (how far the gimbal moved the scene since), grown by rules.min_window_px +
// rules.max_target_speed_px_s * age on each side, clipped; the whole frame when that left it.
[[nodiscard]] cv::Rect search_window_for(const cv::Rect& box, double age_s, cv::Point2d image_shift_px,
                                         cv::Size current_size, const SelectionRules& rules);
// That growth alone: how far (px) a target boxed `age_s` ago can be from where it was.
[[nodiscard]] double search_margin_for(double age_s, const SelectionRules& rules);
// A window that large is searched as the whole frame (re-detection: the best match anywhere).
[[nodiscard]] bool covers_most_of(const cv::Rect& window, cv::Size frame);

// Cuts `box` (source-frame pixels) out of frame `frame_id` and sizes the search window in a frame of
// `current_size`: centred on the box moved by `image_shift_px` (how far the scene moved in the image
// since, e.g. from the gimbal's own motion), grown by rules.max_target_speed_px_s * age on each side.
[[nodiscard]] expected<SelectionCut, SelectionError> cut_selection(
    const FrameRing& ring, std::uint64_t frame_id, cv::Rect2d box, MonoTime now, cv::Size current_size,
    cv::Point2d image_shift_px, const SelectionRules& rules);

// The same checks on a template that came from elsewhere (uploaded or a stored file).
[[nodiscard]] std::optional<SelectionError> check_template(const cv::Mat& patch, cv::Size frame_size,
                                                           const SelectionRules& rules);

}  // namespace skytrack::payload
