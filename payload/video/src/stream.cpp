#include <gst/app/gstappsrc.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "stream_impl.hpp"

namespace skytrack::video {
namespace {

int keyframe_frames(const VideoConfig& c) { return std::max(1, static_cast<int>(std::lround(c.fps * c.keyframe_interval_s))); }

}  // namespace

std::string encoder_description(const VideoConfig& c, cv::Size size) {
  int num = 0;
  int den = 1;
  gst_util_double_to_fraction(c.fps, &num, &den);
  const std::string caps = "video/x-raw,format=BGR,width=" + std::to_string(size.width) +
                           ",height=" + std::to_string(size.height) + ",framerate=" + std::to_string(num) + "/" +
                           std::to_string(den);
  // appsrc: live, our own time stamps, one buffer deep and dropping the older one (never blocks the worker).
  // x264enc: zerolatency (no look-ahead, no B-frames: one unit out per picture in), baseline profile so
  // hardware decoders (and QGroundControl's) play it. x264 repeats SPS/PPS in every key frame, so a viewer that
  // joins late gets them in-band; rtph264pay must not insert them again (config-interval=0): rtph264depay then
  // splits the key frame into two access units, one of them a picture without its stamp.
  return "appsrc name=src is-live=true format=time do-timestamp=false block=false max-buffers=1 leaky-type=downstream"
         " caps=\"" + caps + "\" ! videoconvert ! video/x-raw,format=I420"
         " ! x264enc name=enc tune=zerolatency speed-preset=ultrafast bitrate=" + std::to_string(c.bitrate_kbps) +
         " key-int-max=" + std::to_string(keyframe_frames(c)) +
         " ! video/x-h264,profile=constrained-baseline,stream-format=byte-stream"
         " ! rtph264pay name=pay0 pt=96 config-interval=0 mtu=1400";
}

VideoStream::VideoStream(std::unique_ptr<Impl> impl) : impl_{std::move(impl)} {}

expected<std::unique_ptr<VideoStream>, std::string> VideoStream::open(const VideoConfig& config,
                                                                      cv::Size camera_size, const Clock& clock) {
  if (auto bad = config.validate(); !bad.empty()) {
    FieldErrors named;
    append_prefixed(named, "video", bad);
    return unexpected(to_string(named));
  }
  if (auto ok = videolink::init_gstreamer(); !ok) return unexpected(ok.error());
  const bool udp = config.transport == Transport::udp;
  auto missing = videolink::missing_elements(
      {"appsrc", "videoconvert", "x264enc", "rtph264pay", udp ? "udpsink" : "appsrc"});
  if (!missing.empty()) {
    std::string text = "video: missing GStreamer element(s):";
    for (const auto& m : missing) text += " " + m;
    return unexpected(text);
  }
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->clock = &clock;
  impl->size = config.width_px > 0 ? cv::Size{config.width_px, config.height_px}
                                   : cv::Size{camera_size.width & ~1, camera_size.height & ~1};
  if (impl->size.width < 16 || impl->size.height < 16) {
    return unexpected("video: the camera's picture (" + std::to_string(camera_size.width) + "x" +
                      std::to_string(camera_size.height) + ") is too small to encode");
  }
  if (udp) {
    const auto description = encoder_description(config, impl->size) + " ! udpsink host=" + config.udp_host +
                             " port=" + std::to_string(config.udp_port) + " sync=false async=false";
    auto pipeline = videolink::parse_pipeline(description);
    if (!pipeline) return unexpected("video: " + pipeline.error());
    impl->pipeline = std::move(*pipeline);
    impl->watch_encoder(impl->pipeline.get());
    GstElement* src = gst_bin_get_by_name(GST_BIN(impl->pipeline.get()), "src");
    impl->set_appsrc(src);
    gst_object_unref(src);
    if (gst_element_set_state(impl->pipeline.get(), GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
      const auto why = videolink::pop_bus_error(impl->pipeline.get());
      impl->set_appsrc(nullptr);
      gst_element_set_state(impl->pipeline.get(), GST_STATE_NULL);
      return unexpected("video: cannot start the UDP stream to " + config.uri() + (why.empty() ? "" : ": " + why));
    }
  } else {
    auto server = RtspServer::start(*impl);
    if (!server) return unexpected("video: " + server.error());
    impl->rtsp = std::move(*server);
  }
  Impl* raw = impl.get();
  impl->worker = std::jthread{[raw](std::stop_token stop) { raw->run(stop); }};
  return std::unique_ptr<VideoStream>{new VideoStream{std::move(impl)}};
}

VideoStream::~VideoStream() {
  {
    std::lock_guard lock{impl_->mutex};
    impl_->stopping = true;
  }
  impl_->worker.request_stop();
  impl_->wake.notify_all();
  if (impl_->worker.joinable()) impl_->worker.join();
  impl_->rtsp.reset();
  impl_->set_appsrc(nullptr);
  if (impl_->pipeline) gst_element_set_state(impl_->pipeline.get(), GST_STATE_NULL);
}

void VideoStream::offer(const camera::Frame& frame, const Overlay& overlay) {
  auto& s = *impl_;
  const auto entered = std::chrono::steady_clock::now();  // what this costs the frame loop, for the stats
  const auto period = std::chrono::duration_cast<MonoTime::duration>(std::chrono::duration<double>{1.0 / s.config.fps});
  bool taken = false;
  {
    std::lock_guard lock{s.mutex};
    auto& st = s.offers;
    ++st.offered;
    // A grid of due times at the configured rate; a frame a quarter period early still counts as due, so a
    // camera slightly slower than the stream does not lose every other frame.
    if (s.next_due && frame.capture_time < *s.next_due - period / 4) {
      ++st.skipped_rate;
    } else {
      s.next_due = (s.next_due && *s.next_due + period > frame.capture_time - period) ? *s.next_due + period
                                                                                      : frame.capture_time + period;
      if (s.slot) ++st.dropped_busy;
      s.slot.emplace(frame, overlay);  // cv::Mat shares the pixels: no copy on the frame loop's thread
      taken = true;
    }
    const auto ns = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - entered).count());
    st.offer_ns_total += ns;
    st.offer_ns_max = std::max(st.offer_ns_max, ns);
  }
  if (taken) s.wake.notify_one();
}

void VideoStream::Impl::run(const std::stop_token& stop) {
  while (true) {
    std::optional<std::pair<camera::Frame, Overlay>> job;
    {
      std::unique_lock lock{mutex};
      wake.wait(lock, [&] { return slot.has_value() || stopping || stop.stop_requested(); });
      if (stopping || stop.stop_requested()) return;
      job.swap(slot);
    }
    push(job->first, job->second);
  }
}

void VideoStream::Impl::push(const camera::Frame& frame, const Overlay& overlay) {
  if (frame.image.empty()) return;
  cv::Mat picture = config.burn_in ? burn_in(frame.image, overlay) : frame.image;
  if (picture.channels() == 1) cv::cvtColor(picture, picture, cv::COLOR_GRAY2BGR);
  if (picture.size() != size) cv::resize(picture, picture, size, 0, 0, cv::INTER_AREA);
  if (!picture.isContinuous()) picture = picture.clone();  // else shared read-only, as the frame ring does

  std::lock_guard src_lock{src_mutex};
  if (appsrc == nullptr) {
    std::lock_guard lock{stats_mutex};
    ++work.no_viewer;
    return;
  }
  // The buffer's time is the pipeline's running time now (what do-timestamp would give), which is what the
  // RTSP session's clock expects; the stamp (a meta, then the SEI unit) carries the frame id and capture time.
  GstClockTime pts = 0;
  if (GstClock* c = gst_element_get_clock(appsrc); c != nullptr) {
    const GstClockTime now = gst_clock_get_time(c);
    const GstClockTime base = gst_element_get_base_time(appsrc);
    pts = now > base ? now - base : 0;
    gst_object_unref(c);
  }
  auto* keep = new cv::Mat(picture);  // released by GStreamer when the encoder is done with the pixels
  GstBuffer* buf = gst_buffer_new_wrapped_full(
      GST_MEMORY_FLAG_READONLY, keep->data, keep->total() * keep->elemSize(), 0, keep->total() * keep->elemSize(), keep,
      [](gpointer p) { delete static_cast<cv::Mat*>(p); });
  GST_BUFFER_PTS(buf) = pts;
  videolink::attach_stamp(buf, {frame.id, to_unix_us(frame.capture_wall)});
  GST_BUFFER_DURATION(buf) = static_cast<GstClockTime>(1e9 / config.fps);
  guint64 queued = 0;
  g_object_get(appsrc, "current-level-buffers", &queued, nullptr);
  const GstFlowReturn r = gst_app_src_push_buffer(GST_APP_SRC(appsrc), buf);
  std::lock_guard lock{stats_mutex};
  if (queued > 0) ++work.dropped_busy;  // leaky appsrc: the older buffer goes
  if (r == GST_FLOW_OK) ++work.pushed;
}

void VideoStream::Impl::set_appsrc(GstElement* src) {
  std::lock_guard lock{src_mutex};
  if (appsrc != nullptr) gst_object_unref(appsrc);
  appsrc = src != nullptr ? GST_ELEMENT(gst_object_ref(src)) : nullptr;
}

void VideoStream::Impl::watch_encoder(GstElement* bin) {
  GstElement* enc = gst_bin_get_by_name(GST_BIN(bin), "enc");
  if (enc == nullptr) return;
  GstPad* pad = gst_element_get_static_pad(enc, "src");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, &Impl::on_encoded, this, nullptr);
  gst_object_unref(pad);
  gst_object_unref(enc);
}

GstPadProbeReturn VideoStream::Impl::on_encoded(GstPad*, GstPadProbeInfo* info, gpointer self) {
  auto& s = *static_cast<Impl*>(self);
  GstBuffer* buf = GST_PAD_PROBE_INFO_BUFFER(info);
  if (buf == nullptr) return GST_PAD_PROBE_OK;
  const auto stamp = videolink::read_stamp(buf);  // carried through videoconvert and x264enc as a meta
  GstMapInfo map;
  if (gst_buffer_map(buf, &map, GST_MAP_READ) == FALSE) return GST_PAD_PROBE_OK;
  std::vector<std::uint8_t> unit;
  if (stamp) unit = videolink::insert_before_first_slice({map.data, map.size}, videolink::encode_stamp_nal(*stamp));
  const std::size_t size = stamp ? unit.size() : map.size;
  gst_buffer_unmap(buf, &map);
  {
    std::lock_guard lock{s.stats_mutex};
    ++s.work.encoded;
    s.work.encoded_bytes += size;
  }
  if (!stamp) return GST_PAD_PROBE_OK;
  GstBuffer* out = gst_buffer_new_allocate(nullptr, unit.size(), nullptr);
  gst_buffer_fill(out, 0, unit.data(), unit.size());
  gst_buffer_copy_into(out, buf, static_cast<GstBufferCopyFlags>(GST_BUFFER_COPY_FLAGS | GST_BUFFER_COPY_TIMESTAMPS),
                       0, static_cast<gsize>(-1));
  gst_buffer_unref(buf);
  GST_PAD_PROBE_INFO_DATA(info) = out;
  return GST_PAD_PROBE_OK;
}

StreamStats VideoStream::stats() const {
  StreamStats s;
  {
    std::lock_guard lock{impl_->mutex};
    s = impl_->offers;
  }
  std::lock_guard lock{impl_->stats_mutex};
  const auto& w = impl_->work;
  s.dropped_busy += w.dropped_busy;
  s.no_viewer = w.no_viewer;
  s.pushed = w.pushed;
  s.encoded = w.encoded;
  s.encoded_bytes = w.encoded_bytes;
  if (impl_->rtsp) s.viewers = impl_->rtsp->sessions();
  return s;
}

const VideoConfig& VideoStream::config() const { return impl_->config; }
cv::Size VideoStream::size() const { return impl_->size; }
std::string VideoStream::uri() const { return impl_->config.uri(); }

std::string VideoStream::error() const {
  std::lock_guard lock{impl_->stats_mutex};
  if (impl_->pipeline) {
    if (auto e = videolink::pop_bus_error(impl_->pipeline.get()); !e.empty()) impl_->error = e;
  }
  return impl_->error;
}

cv::Mat burn_in(const cv::Mat& image, const Overlay& overlay) {
  cv::Mat out = image.channels() == 1 ? cv::Mat{} : image.clone();
  if (image.channels() == 1) cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  const int thick = std::max(1, out.cols / 320);
  if (!overlay.window.empty()) cv::rectangle(out, overlay.window, cv::Scalar{160, 160, 160}, thick);
  if (overlay.box && overlay.box->area() > 0) {
    const cv::Scalar colour = overlay.found ? cv::Scalar{0, 220, 0} : cv::Scalar{0, 170, 255};
    cv::rectangle(out, cv::Rect{*overlay.box}, colour, thick + 1);
  }
  return out;
}

}  // namespace skytrack::video
