#include <skytrack/payload/frame_ring.hpp>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace skytrack::payload {

FrameRing::FrameRing(std::size_t capacity) : capacity_{std::max<std::size_t>(capacity, 1)} {}

void FrameRing::push(BufferedFrame frame) {
  if (frames_.size() == capacity_) frames_.pop_front();
  frames_.push_back(std::move(frame));
}

std::optional<BufferedFrame> FrameRing::find(std::uint64_t id) const {
  // Ids increase along the deque (cameras count up), but dropped frames leave gaps: search.
  for (auto it = frames_.rbegin(); it != frames_.rend(); ++it) {
    if (it->id == id) return *it;
  }
  return std::nullopt;
}

std::optional<BufferedFrame> FrameRing::newest() const {
  if (frames_.empty()) return std::nullopt;
  return frames_.back();
}

std::string_view to_string(SelectionError e) {
  switch (e) {
    case SelectionError::unknown_frame: return "unknown frame id";
    case SelectionError::outside_frame: return "selection outside the frame";
    case SelectionError::too_small: return "selection too small";
    case SelectionError::too_large: return "selection too large for the frame";
    case SelectionError::zero_variance: return "template has no contrast";
  }
  return "selection error";
}

std::optional<SelectionError> check_template(const cv::Mat& patch, cv::Size frame_size,
                                             const SelectionRules& rules) {
  if (patch.empty() || patch.cols < rules.min_side_px || patch.rows < rules.min_side_px) {
    return SelectionError::too_small;
  }
  if (patch.cols > rules.max_fraction * frame_size.width || patch.rows > rules.max_fraction * frame_size.height) {
    return SelectionError::too_large;
  }
  cv::Mat grey = patch;
  if (patch.channels() == 3) cv::cvtColor(patch, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean;
  cv::Scalar stddev;
  cv::meanStdDev(grey, mean, stddev);
  if (stddev[0] < rules.min_stddev_grey) return SelectionError::zero_variance;
  return std::nullopt;
}

expected<SelectionCut, SelectionError> cut_selection(const FrameRing& ring, std::uint64_t frame_id,
                                                     cv::Rect2d box, MonoTime now, cv::Size current_size,
                                                     cv::Point2d image_shift_px,
                                                     const SelectionRules& rules) {
  const auto source = ring.find(frame_id);
  if (!source) return unexpected(SelectionError::unknown_frame);
  const cv::Rect2d frame_rect{0, 0, static_cast<double>(source->image.cols),
                              static_cast<double>(source->image.rows)};
  if (!(box.width > 0 && box.height > 0) || !std::isfinite(box.x) || !std::isfinite(box.y)) {
    return unexpected(SelectionError::outside_frame);
  }
  const cv::Rect2d inside = box & frame_rect;
  // More than half of it must lie in the frame; a sliver at the edge is not what the operator meant.
  if (inside.area() < 0.5 * box.area()) return unexpected(SelectionError::outside_frame);
  const cv::Rect px{static_cast<int>(std::lround(inside.x)), static_cast<int>(std::lround(inside.y)),
                    static_cast<int>(std::lround(inside.width)),
                    static_cast<int>(std::lround(inside.height))};
  const cv::Rect clipped = px & cv::Rect{0, 0, source->image.cols, source->image.rows};
  if (clipped.width < rules.min_side_px || clipped.height < rules.min_side_px) {
    return unexpected(SelectionError::too_small);
  }
  SelectionCut cut;
  cut.patch = source->image(clipped).clone();
  if (auto bad = check_template(cut.patch, source->image.size(), rules)) return unexpected(*bad);
  cut.box = clipped;
  cut.age_s = std::max(0.0, seconds_between(source->capture_time, now));
  const double grow = rules.min_window_px + rules.max_target_speed_px_s * cut.age_s;
  const double cx = clipped.x + clipped.width / 2.0 + image_shift_px.x;
  const double cy = clipped.y + clipped.height / 2.0 + image_shift_px.y;
  const double half_w = clipped.width / 2.0 + grow;
  const double half_h = clipped.height / 2.0 + grow;
  const cv::Rect window{static_cast<int>(std::floor(cx - half_w)), static_cast<int>(std::floor(cy - half_h)),
                        static_cast<int>(std::ceil(2 * half_w)), static_cast<int>(std::ceil(2 * half_h))};
  cut.search_window = window & cv::Rect{0, 0, current_size.width, current_size.height};
  if (cut.search_window.width < clipped.width || cut.search_window.height < clipped.height) {
    // The scene moved so far that the old place is off the frame: look everywhere.
    cut.search_window = cv::Rect{0, 0, current_size.width, current_size.height};
  }
  return cut;
}

}  // namespace skytrack::payload
