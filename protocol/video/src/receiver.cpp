#include <skytrack/videolink/receiver.hpp>

#include <gio/gio.h>
#include <gst/app/gstappsink.h>
#include <gst/net/gstnetaddressmeta.h>

#include <charconv>
#include <mutex>

#include <skytrack/videolink/gst.hpp>

namespace skytrack::videolink {
namespace {

std::optional<std::pair<std::string, int>> parse_udp(std::string_view rest) {
  const auto colon = rest.rfind(':');
  if (colon == std::string_view::npos) return std::nullopt;
  int port = 0;
  const auto p = rest.substr(colon + 1);
  const auto [ptr, ec] = std::from_chars(p.data(), p.data() + p.size(), port);
  if (ec != std::errc{} || ptr != p.data() + p.size() || port < 1 || port > 65535) return std::nullopt;
  std::string addr{rest.substr(0, colon)};
  if (addr.empty() || addr.find_first_not_of("0123456789.") != std::string::npos) return std::nullopt;
  return std::pair{addr, port};
}

}  // namespace

struct VideoReceiver::Impl {
  const Clock* clock = nullptr;
  ElementPtr pipeline;
  GstElement* sink = nullptr;  // owned by the pipeline
  mutable std::mutex mutex;
  ReceiverStats stats;

  std::string accept_from;

  // udp:// with accept_from: drops every datagram udpsrc says came from another address.
  static GstPadProbeReturn on_datagram(GstPad*, GstPadProbeInfo* info, gpointer self) {
    auto& impl = *static_cast<Impl*>(self);
    GstBuffer* buf = GST_PAD_PROBE_INFO_BUFFER(info);
    GstNetAddressMeta* meta = buf != nullptr ? gst_buffer_get_net_address_meta(buf) : nullptr;
    bool ours = false;
    if (meta != nullptr && G_IS_INET_SOCKET_ADDRESS(meta->addr)) {
      gchar* text = g_inet_address_to_string(g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(meta->addr)));
      ours = text != nullptr && impl.accept_from == text;
      g_free(text);
    }
    if (ours) return GST_PAD_PROBE_OK;
    std::lock_guard lock{impl.mutex};
    ++impl.stats.refused_datagrams;
    return GST_PAD_PROBE_DROP;
  }

  // Reads the unit's SEI stamp and puts it on the buffer as a meta, which the decoder hands to the picture.
  static GstPadProbeReturn on_unit(GstPad*, GstPadProbeInfo* info, gpointer self) {
    auto& impl = *static_cast<Impl*>(self);
    GstBuffer* buf = GST_PAD_PROBE_INFO_BUFFER(info);
    if (buf == nullptr) return GST_PAD_PROBE_OK;
    GstMapInfo map;
    if (gst_buffer_map(buf, &map, GST_MAP_READ) == FALSE) return GST_PAD_PROBE_OK;
    const auto stamp = find_stamp({map.data, map.size});
    gst_buffer_unmap(buf, &map);
    {
      std::lock_guard lock{impl.mutex};
      ++impl.stats.access_units;
      if (stamp) ++impl.stats.stamped_units;
    }
    if (stamp) {
      buf = gst_buffer_make_writable(buf);
      attach_stamp(buf, *stamp);
      GST_PAD_PROBE_INFO_DATA(info) = buf;
    }
    return GST_PAD_PROBE_OK;
  }
};

expected<std::string, std::string> receiver_pipeline(const ReceiverConfig& c) {
  const std::string latency = std::to_string(std::max(0, c.jitter_latency_ms));
  std::string source;
  if (c.uri.rfind("udp://", 0) == 0) {
    const auto hp = parse_udp(std::string_view{c.uri}.substr(6));
    if (!hp) return unexpected("video uri \"" + c.uri + "\": want udp://ADDRESS:PORT (an IPv4 address, port 1..65535)");
    if (!c.accept_from.empty() && !parse_udp(c.accept_from + ":1")) {
      return unexpected("accept_from \"" + c.accept_from + "\": not an IPv4 address");
    }
    source = "udpsrc name=rx address=" + hp->first + " port=" + std::to_string(hp->second) +
             " caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=H264,payload=96\"" +
             (c.jitter_latency_ms > 0 ? " ! rtpjitterbuffer latency=" + latency : std::string{});
  } else if (c.uri.rfind("rtsp://", 0) == 0) {
    if (c.uri.find_first_of(" \"'!") != std::string::npos) return unexpected("video uri \"" + c.uri + "\": bad characters");
    source = "rtspsrc location=" + c.uri + " latency=" + latency;
  } else {
    return unexpected("video uri \"" + c.uri + "\": want udp://ADDRESS:PORT or rtsp://HOST:PORT/PATH");
  }
  return source +
         " ! rtph264depay name=depay ! video/x-h264,stream-format=byte-stream,alignment=au ! avdec_h264 ! videoconvert"
         " ! video/x-raw,format=BGR ! appsink name=sink max-buffers=8 drop=true sync=false";
}

VideoReceiver::VideoReceiver(std::unique_ptr<Impl> impl) : impl_{std::move(impl)} {}

VideoReceiver::~VideoReceiver() {
  if (impl_ && impl_->pipeline) gst_element_set_state(impl_->pipeline.get(), GST_STATE_NULL);
}

expected<std::unique_ptr<VideoReceiver>, std::string> VideoReceiver::open(const ReceiverConfig& config,
                                                                          const Clock& clock) {
  if (auto ok = init_gstreamer(); !ok) return unexpected(ok.error());
  auto description = receiver_pipeline(config);
  if (!description) return unexpected(description.error());
  const bool rtsp = config.uri.rfind("rtsp://", 0) == 0;
  auto missing = missing_elements({rtsp ? "rtspsrc" : "udpsrc", "rtph264depay", "avdec_h264", "videoconvert", "appsink"});
  if (!missing.empty()) {
    std::string text = "cannot play video: missing GStreamer element(s):";
    for (const auto& m : missing) text += " " + m;
    return unexpected(text);
  }
  auto pipeline = parse_pipeline(*description);
  if (!pipeline) return unexpected(pipeline.error());
  auto impl = std::make_unique<Impl>();
  impl->clock = &clock;
  impl->pipeline = std::move(*pipeline);
  GstBin* bin = GST_BIN(impl->pipeline.get());
  impl->sink = gst_bin_get_by_name(bin, "sink");
  GstElement* depay = gst_bin_get_by_name(bin, "depay");
  GstPad* pad = gst_element_get_static_pad(depay, "src");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, &Impl::on_unit, impl.get(), nullptr);
  gst_object_unref(pad);
  gst_object_unref(depay);
  if (!rtsp && !config.accept_from.empty()) {
    impl->accept_from = config.accept_from;
    GstElement* rx = gst_bin_get_by_name(bin, "rx");
    GstPad* out = gst_element_get_static_pad(rx, "src");
    gst_pad_add_probe(out, GST_PAD_PROBE_TYPE_BUFFER, &Impl::on_datagram, impl.get(), nullptr);
    gst_object_unref(out);
    gst_object_unref(rx);
  }
  gst_object_unref(impl->sink);  // the pipeline keeps it alive
  if (gst_element_set_state(impl->pipeline.get(), GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    const auto why = pop_bus_error(impl->pipeline.get());
    gst_element_set_state(impl->pipeline.get(), GST_STATE_NULL);
    return unexpected("cannot start " + *description + (why.empty() ? std::string{} : ": " + why));
  }
  return std::unique_ptr<VideoReceiver>{new VideoReceiver{std::move(impl)}};
}

std::optional<DecodedFrame> VideoReceiver::next(std::chrono::milliseconds timeout) {
  GstSample* sample = gst_app_sink_try_pull_sample(
      GST_APP_SINK(impl_->sink), static_cast<GstClockTime>(std::chrono::nanoseconds{timeout}.count()));
  if (sample == nullptr) return std::nullopt;
  DecodedFrame out;
  out.decoded_wall = impl_->clock->wall_now();
  GstBuffer* buf = gst_sample_get_buffer(sample);
  GstCaps* caps = gst_sample_get_caps(sample);
  const GstStructure* s = caps != nullptr ? gst_caps_get_structure(caps, 0) : nullptr;
  int w = 0;
  int h = 0;
  GstMapInfo map;
  if (s != nullptr && gst_structure_get_int(s, "width", &w) && gst_structure_get_int(s, "height", &h) && w > 0 &&
      h > 0 && buf != nullptr && gst_buffer_map(buf, &map, GST_MAP_READ)) {
    // videoconvert's BGR rows are padded to 4 bytes.
    const std::size_t stride = (static_cast<std::size_t>(w) * 3 + 3) & ~std::size_t{3};
    if (map.size >= stride * static_cast<std::size_t>(h)) {
      out.image = cv::Mat(h, w, CV_8UC3, map.data, stride).clone();
    }
    gst_buffer_unmap(buf, &map);
    out.stamp = read_stamp(buf);
  }
  gst_sample_unref(sample);
  if (out.image.empty()) return std::nullopt;
  std::lock_guard lock{impl_->mutex};
  ++impl_->stats.frames;
  return out;
}

std::string VideoReceiver::error() { return pop_bus_error(impl_->pipeline.get()); }

ReceiverStats VideoReceiver::stats() const {
  std::lock_guard lock{impl_->mutex};
  return impl_->stats;
}

}  // namespace skytrack::videolink
