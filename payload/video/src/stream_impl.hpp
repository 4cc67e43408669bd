#pragma once
// VideoStream's insides, shared by stream.cpp (mailbox, worker, UDP pipeline) and rtsp_server.cpp.
#include <gst/gst.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <skytrack/video/stream.hpp>
#include <skytrack/videolink/gst.hpp>
#include <skytrack/videolink/stamp.hpp>

namespace skytrack::video {

class RtspServer;

struct VideoStream::Impl {
  VideoConfig config;
  cv::Size size;
  const Clock* clock = nullptr;

  // offer() → worker: the frame loop only ever waits for this lock, which guards nothing but the mailbox and
  // offer()'s own counters (the worker and the encoder's probe count under stats_mutex).
  std::mutex mutex;
  std::condition_variable wake;
  std::optional<std::pair<camera::Frame, Overlay>> slot;
  std::optional<MonoTime> next_due;
  StreamStats offers;   // offered, skipped_rate, dropped_busy (mailbox), offer_ns_*
  bool stopping = false;

  mutable std::mutex stats_mutex;
  StreamStats work;     // pushed, encoded, encoded_bytes, no_viewer, dropped_busy (appsrc)
  std::string error;

  // The encoder's input (the UDP pipeline's appsrc, or the RTSP session's while one is playing).
  std::mutex src_mutex;
  GstElement* appsrc = nullptr;  // a reference of our own while set

  videolink::ElementPtr pipeline;     // UDP
  std::unique_ptr<RtspServer> rtsp;   // RTSP
  std::jthread worker;

  void set_appsrc(GstElement* src);   // takes a reference; nullptr clears
  void run(const std::stop_token& stop);
  void push(const camera::Frame& frame, const Overlay& overlay);
  // Adds the SEI stamp probe on the encoder named "enc" inside `bin`.
  void watch_encoder(GstElement* bin);
  static GstPadProbeReturn on_encoded(GstPad* pad, GstPadProbeInfo* info, gpointer self);
};

// The RTSP side: gst-rtsp-server on a GMainContext of its own, run by a thread it owns.
class RtspServer {
 public:
  [[nodiscard]] static expected<std::unique_ptr<RtspServer>, std::string> start(VideoStream::Impl& stream);
  ~RtspServer();
  RtspServer(const RtspServer&) = delete;
  RtspServer& operator=(const RtspServer&) = delete;
  [[nodiscard]] std::uint64_t sessions() const;

  struct State;

 private:
  explicit RtspServer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace skytrack::video
