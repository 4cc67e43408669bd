#include <skytrack/payload/frame_ring.hpp>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace skytrack::payload {

namespace {
std::size_t image_bytes(const cv::Mat& m) { return m.empty() ? 0 : m.total() * m.elemSize(); }
std::string mib(std::size_t bytes) { return std::to_string((bytes + (std::size_t{1} << 19)) >> 20) + " MiB"; }
}  // namespace

std::optional<std::string> ring_refusal(const FrameRingLimits& limits, int width_px, int height_px) {
  const std::size_t one = static_cast<std::size_t>(std::max(0, width_px)) * static_cast<std::size_t>(std::max(0, height_px)) * 3;
  if (one <= limits.max_bytes) return std::nullopt;
  return "frame_buffer.max_mib: " + mib(limits.max_bytes) + " cannot hold one " + std::to_string(width_px) + "x" +
         std::to_string(height_px) + " camera frame (" + mib(one) + " at 3 bytes per pixel); raise the limit or use a "
         "smaller camera resolution";
}

FrameRing::FrameRing(FrameRingLimits limits) : limits_{limits} {}

void FrameRing::forget(std::deque<BufferedFrame>::iterator it) {
  bytes_ -= image_bytes(it->image);
  frames_.erase(it);
}

void FrameRing::push(BufferedFrame frame) {
  const std::size_t n = image_bytes(frame.image);
  if (n > limits_.max_bytes) {
    ++too_large_;
    return;
  }
  const MonoTime newest = frame.capture_time;
  frames_.push_back(std::move(frame));
  bytes_ += n;
  const auto older_than = [&](const BufferedFrame& f, double s) { return seconds_between(f.capture_time, newest) > s; };
  for (auto it = frames_.begin(); it != frames_.end();) {
    if (older_than(*it, it->sampled ? limits_.keep_s : limits_.recent_s)) {
      bytes_ -= image_bytes(it->image);
      it = frames_.erase(it);
    } else {
      ++it;
    }
  }
  while (bytes_ > limits_.max_bytes) forget(frames_.begin());  // the newest alone fits (checked above)
  high_water_bytes_ = std::max(high_water_bytes_, bytes_);
}

void FrameRing::mark_sampled(std::uint64_t id) {
  for (auto it = frames_.rbegin(); it != frames_.rend(); ++it) {
    if (it->id == id) {
      it->sampled = true;
      return;
    }
  }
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

void FrameHistory::push(const FrameMeta& m) {
  if (!entries_.empty() && m.id <= entries_.back().id) entries_.clear();  // the camera started counting again
  entries_.push_back(m);
  while (entries_.size() > kMaxEntries) entries_.pop_front();
}

std::optional<FrameMeta> FrameHistory::find(std::uint64_t id) const {
  // Ids increase: binary search, then confirm (gaps from dropped frames are fine).
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), id,
                                   [](const FrameMeta& e, std::uint64_t v) { return e.id < v; });
  if (it == entries_.end() || it->id != id) return std::nullopt;
  return *it;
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

double search_margin_for(double age_s, const SelectionRules& rules) {
  return rules.min_window_px + rules.max_target_speed_px_s * std::max(0.0, age_s);
}

cv::Rect search_window_for(const cv::Rect& box, double age_s, cv::Point2d image_shift_px, cv::Size current_size,
                           const SelectionRules& rules) {
  const double grow = search_margin_for(age_s, rules);
  const double cx = box.x + box.width / 2.0 + image_shift_px.x;
  const double cy = box.y + box.height / 2.0 + image_shift_px.y;
  const double half_w = box.width / 2.0 + grow;
  const double half_h = box.height / 2.0 + grow;
  const cv::Rect window{static_cast<int>(std::floor(cx - half_w)), static_cast<int>(std::floor(cy - half_h)),
                        static_cast<int>(std::ceil(2 * half_w)), static_cast<int>(std::ceil(2 * half_h))};
  const cv::Rect frame{0, 0, current_size.width, current_size.height};
  const cv::Rect inside = window & frame;
  // The scene moved so far that the old place is off the frame: look everywhere.
  if (inside.width < box.width || inside.height < box.height) return frame;
  return inside;
}

bool covers_most_of(const cv::Rect& window, cv::Size frame) {
  return 2.0 * window.area() >= static_cast<double>(frame.width) * frame.height;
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
  cut.search_window = search_window_for(clipped, cut.age_s, image_shift_px, current_size, rules);
  return cut;
}

}  // namespace skytrack::payload
