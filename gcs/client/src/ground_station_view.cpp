// The handlers that fill the PayloadView from what the payload reports (tracker, gimbal, parameters,
// text, link statistics, the slow-link tracking summary).
#include <cmath>

#include "ground_station_detail.hpp"
#include "skytrack/gcs/client/ground_station.hpp"

namespace skytrack::gcs {

namespace msg = protocol::msg;
using namespace std::chrono_literals;
using detail::kLinkTimeout;
using detail::rad_to_deg;
using detail::short_name;

void GroundStation::handle(const msg::SkytrackTrackerStatus& m) {
  auto& t = view_.tracker;
  t.state = short_name(protocol::to_string(static_cast<protocol::SkytrackTrackerState>(m.state)),
                       "SKYTRACK_TRACKER_STATE_");
  t.mode = short_name(protocol::to_string(static_cast<protocol::SkytrackMode>(m.mode)), "SKYTRACK_MODE_");
  t.template_source = short_name(protocol::to_string(static_cast<protocol::SkytrackTemplateSource>(m.template_source)),
                                 "SKYTRACK_TEMPLATE_SOURCE_");
  t.frame_id = m.frame_id;
  t.time_usec = m.time_usec;
  t.x_px = m.x;
  t.y_px = m.y;
  t.box_w_px = m.box_width;
  t.box_h_px = m.box_height;
  t.score = m.score;
  t.rotation_deg = m.rotation_deg;
  t.scale = m.scale;
  t.window = PixelRect{m.window_x, m.window_y, m.window_width, m.window_height};
  t.frame_w = m.frame_width;
  t.frame_h = m.frame_height;
  t.fps = m.fps;
  t.latency_ms = m.latency_ms;
  t.process_ms = m.process_ms;
  view_.last_tracker_status = clock_.now();
  samples_.push_back(TrackSample{clock_.now(), t.state, t.error_px()});
  while (samples_.size() > detail::kMaxSamples) samples_.pop_front();
  if (on_tracker_) on_tracker_(t);
}

void GroundStation::handle(const msg::GimbalDeviceAttitudeStatus& m) {
  const double w = m.q[0], x = m.q[1], y = m.q[2], z = m.q[3];
  auto& g = view_.gimbal;
  g.roll_deg = rad_to_deg(std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)));
  g.pitch_deg = rad_to_deg(std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)));
  g.yaw_deg = rad_to_deg(std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)));
  g.pitch_rate_degs = std::isfinite(m.angular_velocity_y) ? rad_to_deg(m.angular_velocity_y) : 0.0;
  g.yaw_rate_degs = std::isfinite(m.angular_velocity_z) ? rad_to_deg(m.angular_velocity_z) : 0.0;
  g.failure_flags = m.failure_flags;
}

void GroundStation::handle(const msg::ParamValue& m) {
  const std::string name{protocol::wire::text(m.param_id)};
  auto& e = view_.params[name];
  e.value = m.param_value;
  e.type = m.param_type;
  e.index = m.param_index;
  view_.param_count = m.param_count;
  if (param_resend_.erase(name) > 0) {
    param_results_[name] = ParamSetOutcome{true, m.param_value, {}};
    event("PARAM " + name + " = " + std::to_string(m.param_value));
  }
  uplink_heard();
}

// "param refused: NAME: REASON" (the payload's make_event(EventKind::param_refused)) ends a pending
// PARAM_SET of NAME with the reason.
void GroundStation::param_refused(std::string_view text) {
  static constexpr std::string_view kPrefix = "param refused: ";
  if (!text.starts_with(kPrefix)) return;
  text.remove_prefix(kPrefix.size());
  const auto colon = text.find(": ");
  if (colon == std::string_view::npos) return;
  const std::string name{text.substr(0, colon)};
  if (param_resend_.erase(name) == 0) return;  // not ours, or already answered
  ParamSetOutcome o;
  o.refused = std::string{text.substr(colon + 2)};
  if (auto it = view_.params.find(name); it != view_.params.end()) o.value = it->second.value;
  param_results_[name] = o;
  uplink_heard();
}

void GroundStation::handle(const msg::Statustext& m) {
  param_refused(protocol::wire::text(m.text));
  static constexpr const char* kSeverity[] = {"EMERG", "ALERT", "CRIT", "ERROR", "WARN", "NOTICE", "INFO", "DEBUG"};
  // The payload says the same thing on both links; one line is enough.
  std::string text = std::string{kSeverity[std::min<int>(m.severity, 7)]} + ": " + std::string{protocol::wire::text(m.text)};
  const MonoTime now = clock_.now();
  if (text == last_statustext_ && now - last_statustext_at_ < 2s) return;
  last_statustext_ = text;
  last_statustext_at_ = now;
  event(text);
}

void GroundStation::handle(const msg::SkytrackLinkStats& m) {
  if (m.link == static_cast<std::uint8_t>(protocol::SkytrackLinkId::UPLINK)) {
    if (m.rx_rejected > view_.link.payload_rx_rejected) {
      event("payload refused " + std::to_string(m.rx_rejected - view_.link.payload_rx_rejected) +
            " uplink frame(s) (signing)");
    }
    view_.link.payload_rx_rejected = m.rx_rejected;
    view_.link.payload_rx_lost = m.rx_lost;
  }
}

namespace {
// CAMERA_TRACKING_IMAGE_STATUS.tracking_status is a bitmask (CAMERA_TRACKING_STATUS_FLAGS): the payload
// reports COASTING as ACTIVE|COASTING and "a target is set but not seen" (acquiring or lost) as ERROR.
// The summary cannot tell acquiring from lost, so that state is SEARCHING.
std::string summary_state(std::uint8_t flags) {
  using F = protocol::CameraTrackingStatusFlags;
  const auto has = [flags](F f) { return (flags & static_cast<std::uint8_t>(f)) != 0; };
  if (has(F::ACTIVE)) return has(F::COASTING) ? "COASTING" : "TRACKING";
  if (has(F::ERROR)) return "SEARCHING";
  return "IDLE";
}
}  // namespace

void GroundStation::handle(const msg::CameraTrackingImageStatus& m) {
  // The slow-link summary (it comes back through the pass-through); only used when no detailed status
  // arrives on the fast link, i.e. exactly when the sampled-frame downlink is out.
  if (view_.last_tracker_status && clock_.now() - *view_.last_tracker_status < kLinkTimeout) return;
  auto& t = view_.tracker;
  t.state = summary_state(m.tracking_status);
  // The target's place, normalised 0..1 in the summary, in camera pixels once the size is known.
  const bool known = std::isfinite(m.point_x) && std::isfinite(m.point_y) && t.frame_w > 0 && t.frame_h > 0;
  t.x_px = known ? m.point_x * t.frame_w : std::nan("");
  t.y_px = known ? m.point_y * t.frame_h : std::nan("");
  view_.last_tracker_summary = clock_.now();
}

}  // namespace skytrack::gcs
