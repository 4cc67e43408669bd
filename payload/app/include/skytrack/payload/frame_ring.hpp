#pragma once
// Recent full-resolution frames by id, so a selection the operator made on a frame that took a
// second to reach the ground is cut from that very frame (DESIGN.md "The protocol": only the frame id
// and a rectangle cross the slow link), then searched for in the current frame with a window that
// grows with the selection's age.
//
// Owned and used by the frame-loop thread only (no locking). Images are cv::Mat headers sharing the
// camera's buffer, so keeping a frame costs no copy as long as the camera does not reuse it.
#include <cstdint>
#include <deque>
#include <optional>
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
};

class FrameRing {
 public:
  explicit FrameRing(std::size_t capacity);
  void push(BufferedFrame frame);  // drops the oldest when full
  [[nodiscard]] std::optional<BufferedFrame> find(std::uint64_t id) const;
  [[nodiscard]] std::optional<BufferedFrame> newest() const;
  [[nodiscard]] std::size_t size() const { return frames_.size(); }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::deque<BufferedFrame> frames_;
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
