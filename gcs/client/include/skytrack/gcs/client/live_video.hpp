#pragma once
// The console's live video: the payload's H.264 stream (or one the operator names) decoded on a worker thread
// (videolink::VideoReceiver: GStreamer's udpsrc/rtspsrc → rtph264depay → avdec_h264 → BGR), the newest picture
// kept in a one-picture mailbox that the ground station's loop empties without ever waiting:
//
//   loop turn:  live.update(view)  — opens/reopens the receiver as config and announcement say, retries a
//                                    failed one, and says (events) when the live picture comes and goes
//               live.take()        — the newest picture decoded since the last take, if any
//               live.playing()     — a picture arrived within video.stale_ms: show it, else the sampled frames
//
// Each picture carries the payload's frame id from its SEI stamp, so a selection drawn on it names that frame.
// Pictures larger than video.max_width_px x max_height_px are dropped before the loop sees them.
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <opencv2/core.hpp>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/gcs/client/payload_view.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::gcs {

// What to play, from the configured source and the payload's announcement: a receiver URI (udp://ADDR:PORT to
// listen on, rtsp://... to connect to), nothing (off; auto with no running stream announced yet), or why an
// announced stream cannot be played (not H.264, a type other than RTSP or RTP/UDP, an unusable URI). Pure.
[[nodiscard]] expected<std::optional<std::string>, std::string> live_video_uri(
    const VideoSection& config, const std::optional<AnnouncedStream>& announced);

struct LiveFrame {
  cv::Mat image;                               // CV_8UC3 BGR, the stream's size
  std::optional<std::uint32_t> frame_id;       // the payload's frame id (SEI stamp; u32 as on the MAVLink side)
  std::optional<std::uint64_t> capture_unix_us;
  WallTime decoded_wall{};
  std::uint64_t sequence = 0;                  // 1, 2, ... per decoded picture
};

struct LiveVideoStats {
  std::uint64_t decoded = 0;     // pictures out of the decoder (within the size bound)
  std::uint64_t taken = 0;       // handed to the loop
  std::uint64_t superseded = 0;  // replaced by a newer picture before the loop took them
  std::uint64_t oversize = 0;    // beyond video.max_*_px: dropped
  std::uint64_t unstamped = 0;   // without a frame stamp (a selection on one becomes CAMERA_TRACK_RECTANGLE)
  std::uint64_t opens = 0;       // receivers started (retries included)
};

// Capture (the payload's clock, in the stamp) → shown (ours): the same clock when both run on one machine.
struct LatencySummary {
  std::size_t frames = 0;
  double median_ms = 0, p95_ms = 0, max_ms = 0;
};

class LiveVideo {
 public:
  using EventFn = std::function<void(const std::string&)>;
  LiveVideo(const VideoSection& config, const Clock& clock, EventFn on_event);
  ~LiveVideo();  // stops the worker (and the pipeline) within ~100 ms
  LiveVideo(const LiveVideo&) = delete;
  LiveVideo& operator=(const LiveVideo&) = delete;

  void update(const PayloadView& view);
  [[nodiscard]] std::optional<LiveFrame> take();
  [[nodiscard]] bool playing() const;
  // What the status pane says: "LIVE udp://0.0.0.0:5600 320x240 15.0 fps" / "sampled frames (no picture on
  // udp://... for 2.0 s)" / "off: sampled frames" / "waiting for the payload's announcement".
  [[nodiscard]] std::string status() const;
  [[nodiscard]] std::optional<std::string> uri() const { return uri_; }
  [[nodiscard]] LiveVideoStats stats() const;

  // The console drew `frame` at `shown`: counted for the latency summary (capture → shown).
  void note_shown(const LiveFrame& frame, WallTime shown);
  [[nodiscard]] LatencySummary latency() const;

  struct Shared;

 private:
  void start(const std::string& uri);
  void stop();
  void note_failure(MonoTime now);
  void note_playing(MonoTime now);

  VideoSection config_;
  const Clock& clock_;
  EventFn on_event_;
  std::optional<std::string> uri_;
  std::string plan_error_;
  std::string last_failure_;
  std::unique_ptr<Shared> shared_;
  std::jthread worker_;  // decodes into *shared_; joined before another starts and on destruction
  MonoTime opened_at_{};
  std::optional<MonoTime> retry_at_;
  bool was_playing_ = false;
  bool said_waiting_ = false;
  std::deque<double> latency_ms_;  // the last few thousand frames shown
  double fps_ = 0;                 // pictures per second decoded, over the last second or so
  std::uint64_t fps_count_ = 0;
  MonoTime fps_since_{};
  cv::Size size_;
};

}  // namespace skytrack::gcs
