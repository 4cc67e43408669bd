#include "skytrack/gcs/client/station.hpp"

#include <cmath>

namespace skytrack::gcs {

FrameOverlay overlay_from(const TrackerView& t, int image_w, int image_h) {
  FrameOverlay o;
  const double sx = t.frame_w > 0 && image_w > 0 ? static_cast<double>(image_w) / t.frame_w : 1.0;
  const double sy = t.frame_h > 0 && image_h > 0 ? static_cast<double>(image_h) / t.frame_h : 1.0;
  const auto px = [](double v) { return static_cast<int>(std::lround(v)); };
  if (t.state != "IDLE" && std::isfinite(t.x_px) && std::isfinite(t.y_px) && t.box_w_px > 0 && t.box_h_px > 0) {
    o.track_box = PixelRect{px((t.x_px - t.box_w_px / 2) * sx), px((t.y_px - t.box_h_px / 2) * sy),
                            px(t.box_w_px * sx), px(t.box_h_px * sy)};
    o.rotation_deg = t.rotation_deg;
  }
  if (t.state != "IDLE" && t.window.w > 0 && t.window.h > 0) {
    o.search_window = PixelRect{px(t.window.x * sx), px(t.window.y * sy), px(t.window.w * sx), px(t.window.h * sy)};
  }
  char caption[96];
  std::snprintf(caption, sizeof caption, "%s %.2f #%u", t.state.c_str(), std::isfinite(t.score) ? t.score : 0.0,
                t.frame_id);
  o.caption = caption;
  return o;
}

TelemetryRow telemetry_row(const PayloadView& v, WallTime t) {
  TelemetryRow r;
  const auto& k = v.tracker;
  r.time_unix_us = to_unix_us(t);
  r.frame_id = k.frame_id;
  r.state = k.state;
  r.score = k.score;
  r.target_x_px = k.x_px;
  r.target_y_px = k.y_px;
  r.error_px = k.error_px();
  r.window_x = k.window.x;
  r.window_y = k.window.y;
  r.window_w = k.window.w;
  r.window_h = k.window.h;
  r.rotation_deg = k.rotation_deg;
  r.gimbal_pitch_deg = v.gimbal.pitch_deg;
  r.gimbal_yaw_deg = v.gimbal.yaw_deg;
  r.gimbal_pitch_rate_degs = v.gimbal.pitch_rate_degs;
  r.gimbal_yaw_rate_degs = v.gimbal.yaw_rate_degs;
  r.payload_fps = k.fps;
  r.latency_ms = k.latency_ms;
  r.rtt_ms = v.link.rtt_ms.value_or(std::nan(""));
  const auto& sg = v.link.rx_signing;
  r.rx_signed = sg.accepted_signed;
  r.rx_unsigned = sg.accepted_unsigned;
  r.rx_refused_unsigned = sg.unsigned_frame;
  r.rx_refused_bad_signature = sg.bad_signature;
  r.rx_refused_replay = sg.replay;
  r.rx_refused_too_old = sg.too_old + sg.too_many_streams;
  return r;
}

expected<std::unique_ptr<Station>, std::string> Station::open(const GcsConfig& config, const Clock& clock,
                                                              const std::string& kind,
                                                              std::filesystem::path session_folder) {
  auto s = std::unique_ptr<Station>(new Station(config, clock));
  auto loop = link::EventLoop::create(clock);
  if (!loop) return unexpected("event loop: " + loop.error().message());
  s->loop_ = std::move(*loop);
  s->station_ = std::make_unique<GroundStation>(config, clock);
  if (session_folder.empty()) session_folder = SessionWriter::new_folder(config.session.root, clock.wall_now(), kind);
  s->session_ = std::make_unique<SessionWriter>(session_folder,
                                                SessionOptions{config.session.write_frames, config.session.write_overlays});
  Station* raw = s.get();
  s->station_->set_on_event([raw](const std::string& text) {
    raw->session_->record_event(text, raw->clock_.wall_now());
    if (raw->on_event_) raw->on_event_(text);
  });
  s->station_->set_on_tracker([raw](const TrackerView&) {
    raw->session_->record_telemetry(telemetry_row(raw->station_->view(), raw->clock_.wall_now()));
  });
  s->station_->set_on_frame([raw](const ReceivedFrame& f) {
    raw->session_->record_image(f.header.frame_id, f.jpeg, overlay_from(raw->station_->view().tracker, f.header.width, f.header.height));
  });
  auto link = GroundLink::open(config, *s->loop_, *s->station_);
  if (!link) return unexpected(link.error());
  s->link_ = std::move(*link);
  s->link_->set_frame_tap([raw](std::span<const std::uint8_t> bytes, bool) {
    raw->session_->record_mavlink(bytes, raw->clock_.wall_now());
  });
  s->station_->event("session " + session_folder.string() + ", " + s->link_->describe());
  return s;
}

Station::~Station() {
  link_.reset();
  if (session_) session_->flush();
}

void Station::spin(std::chrono::nanoseconds max_wait) {
  loop_->run_once(max_wait);
  if (auto e = session_->take_error()) {
    station_->event("session recording failed: " + *e + " (the link keeps working)");
  }
}

bool Station::spin_until(const std::function<bool()>& done, std::chrono::nanoseconds timeout) {
  const auto end = clock_.now() + timeout;
  while (!done()) {
    const auto left = end - clock_.now();
    if (left <= std::chrono::nanoseconds{0}) return done();
    spin(std::min<std::chrono::nanoseconds>(left, std::chrono::milliseconds{20}));
  }
  return true;
}

}  // namespace skytrack::gcs
