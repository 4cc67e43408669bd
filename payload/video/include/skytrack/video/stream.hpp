#pragma once
// The payload's live video: camera frames → H.264 → RTP, to one UDP address or from an RTSP server.
//
//   frame loop ──offer()──▶ [one-frame mailbox] ──worker thread──▶ burn-in, scale, frame stamp
//     ──▶ appsrc (1 buffer, leaky) ▶ videoconvert ▶ x264enc (zerolatency, baseline) ▶ [stamp SEI probe]
//     ──▶ rtph264pay ──▶ udpsink HOST:PORT  |  the RTSP server's session (gst-rtsp-server, mount PATH)
//
// offer() never blocks and does no image work: it skips frames beyond the configured rate and swaps the
// frame (a reference, not a copy) into the mailbox, replacing one the worker has not taken yet. When the
// encoder is behind, appsrc drops the older buffer. Both drops are counted. Each access unit carries the
// frame's id and capture time in an SEI stamp (skytrack/videolink/stamp.hpp), so a viewer can name the
// frame it shows (selection on live video) and measure capture → display latency.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <skytrack/camera/camera.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/video/config.hpp>

namespace skytrack::video {

// What the tracker knows about the frame, drawn into the picture when burn-in is on.
struct Overlay {
  std::optional<cv::Rect2d> box;  // the target in the frame's pixels
  bool found = false;             // detected in this frame (green) or only predicted (amber)
  cv::Rect window;                // the search window; empty = none
};

// Where the frame loop hands its frames; a sink must return at once.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void offer(const camera::Frame& frame, const Overlay& overlay) = 0;
};

struct StreamStats {
  std::uint64_t offered = 0;        // frames the loop offered
  std::uint64_t skipped_rate = 0;   // beyond the configured frame rate
  std::uint64_t dropped_busy = 0;   // replaced before the worker took them, or dropped by appsrc (encoder behind)
  std::uint64_t no_viewer = 0;      // RTSP with nobody connected
  std::uint64_t pushed = 0;         // into the encoder
  std::uint64_t encoded = 0;        // access units out of the encoder
  std::uint64_t encoded_bytes = 0;
  std::uint64_t viewers = 0;        // RTSP sessions now (UDP: 0)
  std::uint64_t offer_ns_total = 0; // time spent inside offer(), on the frame loop's thread
  std::uint64_t offer_ns_max = 0;
};

class VideoStream final : public FrameSink {
 public:
  // Builds the pipeline (or RTSP server) and starts the worker. `camera_size` is used when the config
  // gives no size. Errors name the missing GStreamer element and its Debian package, a port in use, etc.
  [[nodiscard]] static expected<std::unique_ptr<VideoStream>, std::string> open(const VideoConfig& config,
                                                                                cv::Size camera_size,
                                                                                const Clock& clock);
  ~VideoStream() override;  // stops the worker, the pipeline and the server
  VideoStream(const VideoStream&) = delete;
  VideoStream& operator=(const VideoStream&) = delete;

  void offer(const camera::Frame& frame, const Overlay& overlay) override;

  [[nodiscard]] StreamStats stats() const;
  [[nodiscard]] const VideoConfig& config() const;
  [[nodiscard]] cv::Size size() const;   // of the encoded picture
  [[nodiscard]] std::string uri() const; // where viewers find it (VIDEO_STREAM_INFORMATION)
  // The last error the pipeline reported (empty = none); e.g. "udpsink: could not send".
  [[nodiscard]] std::string error() const;

  struct Impl;

 private:
  explicit VideoStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The burn-in: the box and window drawn over a copy of `image` (the camera's frame is shared, never written).
[[nodiscard]] cv::Mat burn_in(const cv::Mat& image, const Overlay& overlay);

// The encoder branch shared by both transports (appsrc "src" … "pay0"), for the README and tests.
[[nodiscard]] std::string encoder_description(const VideoConfig& config, cv::Size size);

}  // namespace skytrack::video
