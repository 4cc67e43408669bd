#pragma once
// What both ends of the video stream need from GStreamer: initialising it once per process (gst_init_check
// is idempotent and thread-safe), checking that the elements a pipeline names are installed (so a missing
// Debian package is named instead of a pipeline that silently never plays), and owning its objects.
#include <gst/gst.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/shared/expected.hpp>
#include <skytrack/videolink/stamp.hpp>

namespace skytrack::videolink {

// gst_init_check, once; the error names what failed.
[[nodiscard]] expected<void, std::string> init_gstreamer();

// The element factories of `names` that are not installed, with the Debian package that ships each.
[[nodiscard]] std::vector<std::string> missing_elements(const std::vector<std::string_view>& names);

struct GstObjectUnref {
  void operator()(void* p) const { gst_object_unref(p); }
};
using ElementPtr = std::unique_ptr<GstElement, GstObjectUnref>;

// gst_parse_launch with the error as text.
[[nodiscard]] expected<ElementPtr, std::string> parse_pipeline(const std::string& description);

// The first ERROR on a pipeline's bus since the last call, as "element: message (debug)"; empty when none.
[[nodiscard]] std::string pop_bus_error(GstElement* pipeline);

// The frame stamp riding on a buffer through encoder or decoder: a GstReferenceTimestampMeta with the caps
// "timestamp/x-skytrack-frame" (timestamp = frame id, duration = capture time in µs). GstVideoEncoder,
// GstVideoDecoder and GstBaseTransform copy such untagged metas from each input frame to its output, whatever
// they do to the presentation times (x264enc shifts them by 1000 hours), so a stamp follows its picture.
void attach_stamp(GstBuffer* writable_buffer, const FrameStamp& stamp);
[[nodiscard]] std::optional<FrameStamp> read_stamp(GstBuffer* buffer);

}  // namespace skytrack::videolink
