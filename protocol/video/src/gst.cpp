#include <skytrack/videolink/gst.hpp>

#include <map>
#include <mutex>

namespace skytrack::videolink {

expected<void, std::string> init_gstreamer() {
  static std::once_flag once;
  static std::string error;
  std::call_once(once, [] {
    GError* err = nullptr;
    if (gst_init_check(nullptr, nullptr, &err) == FALSE) {
      error = std::string{"GStreamer would not initialise: "} + (err != nullptr ? err->message : "unknown error");
      if (err != nullptr) g_error_free(err);
    }
  });
  if (!error.empty()) return unexpected(error);
  return {};
}

std::vector<std::string> missing_elements(const std::vector<std::string_view>& names) {
  static const std::map<std::string_view, std::string_view> package{
      {"appsrc", "gstreamer1.0-plugins-base"},       {"appsink", "gstreamer1.0-plugins-base"},
      {"videoconvert", "gstreamer1.0-plugins-base"}, {"videoscale", "gstreamer1.0-plugins-base"},
      {"x264enc", "gstreamer1.0-plugins-ugly"},      {"rtph264pay", "gstreamer1.0-plugins-good"},
      {"rtph264depay", "gstreamer1.0-plugins-good"}, {"udpsink", "gstreamer1.0-plugins-good"},
      {"udpsrc", "gstreamer1.0-plugins-good"},       {"rtpjitterbuffer", "gstreamer1.0-plugins-good"},
      {"rtspsrc", "gstreamer1.0-plugins-good"},      {"avdec_h264", "gstreamer1.0-libav"},
  };
  std::vector<std::string> out;
  for (const auto name : names) {
    GstElementFactory* f = gst_element_factory_find(std::string{name}.c_str());
    if (f != nullptr) {
      gst_object_unref(f);
      continue;
    }
    const auto it = package.find(name);
    out.push_back(std::string{name} + (it != package.end() ? " (Debian package " + std::string{it->second} + ")" : ""));
  }
  return out;
}

expected<ElementPtr, std::string> parse_pipeline(const std::string& description) {
  GError* err = nullptr;
  GstElement* p = gst_parse_launch(description.c_str(), &err);
  if (err != nullptr) {
    std::string text = err->message;
    g_error_free(err);
    if (p != nullptr) gst_object_unref(p);
    return unexpected("pipeline \"" + description + "\": " + text);
  }
  if (p == nullptr) return unexpected("pipeline \"" + description + "\" could not be built");
  return ElementPtr{p};
}

std::string pop_bus_error(GstElement* pipeline) {
  GstBus* bus = gst_element_get_bus(pipeline);
  if (bus == nullptr) return {};
  std::string out;
  if (GstMessage* m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR); m != nullptr) {
    GError* err = nullptr;
    gchar* debug = nullptr;
    gst_message_parse_error(m, &err, &debug);
    out = std::string{GST_OBJECT_NAME(GST_MESSAGE_SRC(m))} + ": " + (err != nullptr ? err->message : "error");
    if (debug != nullptr) out += std::string{" ("} + debug + ")";
    if (err != nullptr) g_error_free(err);
    g_free(debug);
    gst_message_unref(m);
  }
  gst_object_unref(bus);
  return out;
}

namespace {
GstCaps* stamp_caps() {
  static GstCaps* caps = gst_caps_new_empty_simple("timestamp/x-skytrack-frame");  // lives as long as the process
  return caps;
}
}  // namespace

void attach_stamp(GstBuffer* buffer, const FrameStamp& stamp) {
  gst_buffer_add_reference_timestamp_meta(buffer, stamp_caps(), static_cast<GstClockTime>(stamp.frame_id),
                                          static_cast<GstClockTime>(stamp.capture_unix_us));
}

std::optional<FrameStamp> read_stamp(GstBuffer* buffer) {
  GstReferenceTimestampMeta* m = gst_buffer_get_reference_timestamp_meta(buffer, stamp_caps());
  if (m == nullptr) return std::nullopt;
  return FrameStamp{static_cast<std::uint64_t>(m->timestamp), static_cast<std::uint64_t>(m->duration)};
}

}  // namespace skytrack::videolink
