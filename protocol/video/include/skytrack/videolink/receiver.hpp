#pragma once
// Plays the payload's live stream back into frames: what the ground station shows and what the tests and
// the latency benchmark decode. A GStreamer pipeline of Debian's stock elements — the same ones a
// QGroundControl or gst-launch viewer uses —
//
//   udp://ADDR:PORT   udpsrc (RTP/H.264, payload 96) ─┐
//   rtsp://HOST:PORT/PATH   rtspsrc ──────────────────┴▶ rtph264depay ▶ [stamp probe] ▶ avdec_h264 ▶ videoconvert
//                                                         ▶ appsink (BGR)
//
// with a probe after the depayloader that reads each access unit's frame stamp (stamp.hpp) and hands it to
// the picture decoded from that unit (matched by presentation time). A stream without stamps still plays;
// its frames have no frame id.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/videolink/stamp.hpp>

namespace skytrack::videolink {

struct ReceiverConfig {
  std::string uri;              // udp://0.0.0.0:5600 (listen) or rtsp://127.0.0.1:8554/skytrack
  int jitter_latency_ms = 0;    // rtpjitterbuffer / rtspsrc latency; 0 = show frames as they come
  // udp://: only datagrams from this IPv4 address are played ("" = from anyone). RTP has no authentication,
  // so without it anyone who can reach the port can put pictures on the screen.
  std::string accept_from{};
};

struct DecodedFrame {
  cv::Mat image;                      // CV_8UC3 BGR
  std::optional<FrameStamp> stamp;    // the payload's frame id and capture time, when the unit had one
  WallTime decoded_wall{};            // when the picture came out of the decoder (the receiver's clock)
};

struct ReceiverStats {
  std::uint64_t access_units = 0;     // H.264 units out of the depayloader
  std::uint64_t stamped_units = 0;    // of them, with a frame stamp
  std::uint64_t frames = 0;           // decoded pictures handed out
  std::uint64_t refused_datagrams = 0;  // from an address other than accept_from
};

class VideoReceiver {
 public:
  // Builds and starts the pipeline; the error names a bad URI, a missing element (and its Debian package) or
  // what GStreamer refused.
  [[nodiscard]] static expected<std::unique_ptr<VideoReceiver>, std::string> open(const ReceiverConfig& config,
                                                                                   const Clock& clock);
  ~VideoReceiver();
  VideoReceiver(const VideoReceiver&) = delete;
  VideoReceiver& operator=(const VideoReceiver&) = delete;

  // The next decoded frame, waiting at most `timeout`; nullopt on timeout or when the pipeline failed
  // (error() then says why).
  [[nodiscard]] std::optional<DecodedFrame> next(std::chrono::milliseconds timeout);
  [[nodiscard]] std::string error();
  [[nodiscard]] ReceiverStats stats() const;

  struct Impl;

 private:
  explicit VideoReceiver(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "udp://ADDR:PORT" → the gst-launch description of the receiving pipeline (for the README and tests too).
[[nodiscard]] expected<std::string, std::string> receiver_pipeline(const ReceiverConfig& config);

}  // namespace skytrack::videolink
