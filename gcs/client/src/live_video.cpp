#include "skytrack/gcs/client/live_video.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <mutex>
#include <vector>

#include "skytrack/protocol/messages.hpp"
#include "skytrack/videolink/receiver.hpp"

namespace skytrack::gcs {

using namespace std::chrono_literals;

namespace {
constexpr auto kRetryAfter = 3s;
constexpr std::size_t kLatencyKept = 5000;

// VIDEO_STREAM_INFORMATION.uri for RTP/UDP: the port (the spec's form, "5600"), or udp://ADDR:PORT.
std::optional<int> announced_port(std::string_view uri) {
  if (uri.starts_with("udp://")) {
    const auto colon = uri.rfind(':');
    uri = colon == std::string_view::npos ? std::string_view{} : uri.substr(colon + 1);
  }
  int port = 0;
  const auto [end, ec] = std::from_chars(uri.data(), uri.data() + uri.size(), port);
  if (uri.empty() || ec != std::errc{} || end != uri.data() + uri.size() || port < 1 || port > 65535) return std::nullopt;
  return port;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

expected<std::optional<std::string>, std::string> live_video_uri(const VideoSection& c,
                                                                 const std::optional<AnnouncedStream>& a) {
  const auto udp = [&](int port) { return "udp://" + c.listen_address + ":" + std::to_string(port); };
  switch (c.source.kind) {
    case VideoSourceKind::off: return std::optional<std::string>{};
    case VideoSourceKind::udp: return std::optional<std::string>{udp(c.source.udp_port)};
    case VideoSourceKind::rtsp: return std::optional<std::string>{c.source.rtsp_url};
    case VideoSourceKind::automatic: break;
  }
  if (!a || !a->running) return std::optional<std::string>{};
  if (a->encoding != 0 && a->encoding != static_cast<std::uint8_t>(protocol::VideoStreamEncoding::H264)) {
    return unexpected(fmt::format("the announced stream is not H.264 (VIDEO_STREAM_ENCODING {})", a->encoding));
  }
  if (a->type == static_cast<std::uint8_t>(protocol::VideoStreamType::RTPUDP)) {
    const auto port = announced_port(a->uri);
    if (!port) return unexpected("the announced RTP/UDP stream names no port (uri \"" + a->uri + "\")");
    return std::optional<std::string>{udp(*port)};
  }
  if (a->type == static_cast<std::uint8_t>(protocol::VideoStreamType::RTSP)) {
    if (!plausible_rtsp_url(a->uri)) return unexpected("the announced RTSP URL is not usable (\"" + a->uri + "\")");
    return std::optional<std::string>{a->uri};
  }
  return unexpected(fmt::format("the announced stream's type {} is not played (RTSP and RTP/UDP only)", a->type));
}

struct LiveVideo::Shared {
  const Clock* clock = nullptr;
  int max_w = 0, max_h = 0;
  mutable std::mutex mutex;
  std::optional<LiveFrame> slot;
  std::optional<MonoTime> last_picture;
  cv::Size last_size;
  LiveVideoStats stats;
  std::optional<std::string> failure;  // the worker ended on this (cleared when another starts)

  std::string accept_from;

  void run(const std::stop_token& stop, const std::string& uri) {
    auto rx = videolink::VideoReceiver::open({uri, 0, accept_from}, *clock);
    if (!rx) {
      fail(rx.error());
      return;
    }
    while (!stop.stop_requested()) {
      auto f = (*rx)->next(100ms);
      if (!f) {
        if (auto e = (*rx)->error(); !e.empty()) {
          fail(e);
          return;
        }
        continue;
      }
      std::lock_guard lock{mutex};
      if (f->image.cols > max_w || f->image.rows > max_h) {
        ++stats.oversize;
        continue;
      }
      ++stats.decoded;
      if (!f->stamp) ++stats.unstamped;
      if (slot) ++stats.superseded;
      LiveFrame out;
      out.image = std::move(f->image);
      if (f->stamp) {
        out.frame_id = static_cast<std::uint32_t>(f->stamp->frame_id);
        out.capture_unix_us = f->stamp->capture_unix_us;
      }
      out.decoded_wall = f->decoded_wall;
      out.sequence = stats.decoded;
      last_size = out.image.size();
      slot = std::move(out);
      last_picture = clock->now();
    }
  }
  void fail(const std::string& why) {
    std::lock_guard lock{mutex};
    failure = why;
  }
};

LiveVideo::LiveVideo(const VideoSection& config, const Clock& clock, EventFn on_event)
    : config_{config}, clock_{clock}, on_event_{std::move(on_event)}, shared_{std::make_unique<Shared>()} {
  shared_->clock = &clock_;
  shared_->max_w = config.max_width_px;
  shared_->max_h = config.max_height_px;
  shared_->accept_from = config.accept_from;
  fps_since_ = clock_.now();
}

LiveVideo::~LiveVideo() { stop(); }

void LiveVideo::start(const std::string& uri) {
  stop();
  {
    std::lock_guard lock{shared_->mutex};
    shared_->failure.reset();
    ++shared_->stats.opens;
  }
  opened_at_ = clock_.now();
  said_waiting_ = false;
  Shared* s = shared_.get();
  worker_ = std::jthread{[s, uri](std::stop_token stop) { s->run(stop, uri); }};
}

void LiveVideo::stop() {
  if (!worker_.joinable()) return;
  worker_.request_stop();
  worker_.join();
}

void LiveVideo::update(const PayloadView& view) {
  const MonoTime now = clock_.now();
  auto plan = live_video_uri(config_, view.video);
  std::optional<std::string> want;
  if (!plan) {
    if (plan.error() != plan_error_) on_event_("live video: " + plan.error() + "; showing the sampled frames");
    plan_error_ = plan.error();
  } else {
    plan_error_.clear();
    want = *plan;
  }
  if (want != uri_) {
    stop();
    uri_ = want;
    retry_at_.reset();
    last_failure_.clear();
    if (uri_) {
      on_event_("live video: opening " + *uri_);
      start(*uri_);
    }
  }
  if (uri_) note_failure(now);
  note_playing(now);
}

void LiveVideo::note_failure(MonoTime now) {
  std::optional<std::string> failure;
  {
    std::lock_guard lock{shared_->mutex};
    failure = shared_->failure;
  }
  if (!failure) return;
  if (!retry_at_) {
    if (*failure != last_failure_) {
      on_event_("live video: " + *uri_ + ": " + *failure + " (retrying every 3 s; showing the sampled frames)");
    }
    last_failure_ = *failure;
    retry_at_ = now + kRetryAfter;
  } else if (now >= *retry_at_) {
    retry_at_.reset();
    start(*uri_);
  }
}

void LiveVideo::note_playing(MonoTime now) {
  std::uint64_t decoded = 0;
  {
    std::lock_guard lock{shared_->mutex};
    decoded = shared_->stats.decoded;
    size_ = shared_->last_size;
  }
  if (now - fps_since_ >= 1s) {
    fps_ = static_cast<double>(decoded - fps_count_) / std::chrono::duration<double>(now - fps_since_).count();
    fps_count_ = decoded;
    fps_since_ = now;
  }
  const bool p = playing();
  const double stale_s = config_.stale_ms / 1000.0;
  if (p && !was_playing_) {
    on_event_(fmt::format("live video: playing {} ({}x{})", uri_.value_or("?"), size_.width, size_.height));
  } else if (!p && was_playing_) {
    on_event_(fmt::format("live video: no picture from {} for {:.1f} s: showing the sampled frames", uri_.value_or("?"),
                          stale_s));
  } else if (!p && uri_ && !said_waiting_ && now - opened_at_ >= std::chrono::milliseconds{config_.stale_ms}) {
    on_event_(fmt::format("live video: no picture from {} after {:.1f} s: showing the sampled frames", *uri_, stale_s));
    said_waiting_ = true;
  }
  was_playing_ = p;
}

std::optional<LiveFrame> LiveVideo::take() {
  std::lock_guard lock{shared_->mutex};
  if (!shared_->slot) return std::nullopt;
  ++shared_->stats.taken;
  std::optional<LiveFrame> out = std::move(shared_->slot);
  shared_->slot.reset();
  return out;
}

bool LiveVideo::playing() const {
  std::lock_guard lock{shared_->mutex};
  return uri_ && shared_->last_picture &&
         clock_.now() - *shared_->last_picture < std::chrono::milliseconds{config_.stale_ms};
}

std::string LiveVideo::status() const {
  if (config_.source.kind == VideoSourceKind::off) return "off: sampled frames";
  if (!plan_error_.empty()) return "sampled frames: " + plan_error_;
  if (!uri_) return "sampled frames: no stream announced";
  if (playing()) return fmt::format("LIVE {}x{} {:.1f} fps", size_.width, size_.height, fps_);
  std::lock_guard lock{shared_->mutex};
  if (shared_->failure) return "sampled frames: " + *shared_->failure;
  return "sampled frames: no live picture";
}

LiveVideoStats LiveVideo::stats() const {
  std::lock_guard lock{shared_->mutex};
  return shared_->stats;
}

void LiveVideo::note_shown(const LiveFrame& frame, WallTime shown) {
  if (!frame.capture_unix_us) return;
  latency_ms_.push_back((static_cast<double>(to_unix_us(shown)) - static_cast<double>(*frame.capture_unix_us)) / 1e3);
  while (latency_ms_.size() > kLatencyKept) latency_ms_.pop_front();
}

LatencySummary LiveVideo::latency() const {
  const std::vector<double> v{latency_ms_.begin(), latency_ms_.end()};
  if (v.empty()) return {};
  return LatencySummary{v.size(), percentile(v, 0.5), percentile(v, 0.95), *std::max_element(v.begin(), v.end())};
}

}  // namespace skytrack::gcs
