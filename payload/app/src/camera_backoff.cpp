#include <skytrack/payload/camera_backoff.hpp>

#include <algorithm>

namespace skytrack::payload {

std::optional<StatusEvent> CameraBackoff::failed(const std::string& why, MonoTime now) {
  ++failures_;
  reason_ = why;
  const bool was_up = !down_;
  wait_ = was_up ? settings_.min_wait : std::min(wait_ * 2, settings_.max_wait);
  down_ = true;
  retry_at_ = now + wait_;
  if (!was_up) return std::nullopt;
  return make_event(EventKind::camera_failed, why);
}

std::optional<StatusEvent> CameraBackoff::succeeded() {
  if (!down_) return std::nullopt;
  down_ = false;
  wait_ = std::chrono::milliseconds{0};
  reason_.clear();
  return make_event(EventKind::camera_back);
}

}  // namespace skytrack::payload
