#pragma once
// One camera interface; sources chosen by URI (see uri.hpp):
//   v4l2:/dev/videoN   a live camera (OpenCV's V4L2 backend, named explicitly; reads on a thread, bounded)
//   file:PATH          a video file (FFmpeg backend, open/read timeouts) or an image-sequence pattern
//                      such as file:img/%04d.jpg (OpenCV's image-sequence backend)
//   images:DIR         a folder of JPEG/PNG frames in name order
//   sim:[CONFIG]       the simulated world (skytrack::sim); empty = the embedded default
//   crop:SOURCE        a virtual gimbal: a window driven by the pointing, moving over frames of SOURCE
// Options ride in a query after the last '?': e.g. images:/data/img?fps=25&loop=1, crop:file:a.avi?width=640.
//
// Frame ids start at 1 and increase by one per frame the source produced; skipped or dropped frames
// leave gaps. capture_time is on the injected clock: for v4l2 when the frame arrived; for files,
// folders and the sim it is the frame's nominal time, open time + index / fps, in both pacings.
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/enum_names.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/sim/simulator.hpp>
#include <string>
#include <string_view>

namespace skytrack::camera {

struct Frame {
  std::uint64_t id = 0;
  MonoTime capture_time{};
  WallTime capture_wall{};
  cv::Mat image;  // CV_8UC3 BGR, or CV_8UC1 when the source was opened with grey=1
};

enum class CameraKind : std::uint8_t { v4l2, file, images, sim, crop };
// The URI schemes (v4l2:, file:, ...) by which a config names each kind.
inline constexpr EnumNames<CameraKind, 5> kCameraKindNames{{{"v4l2", CameraKind::v4l2},
                                                           {"file", CameraKind::file},
                                                           {"images", CameraKind::images},
                                                           {"sim", CameraKind::sim},
                                                           {"crop", CameraKind::crop}}};
[[nodiscard]] std::string_view to_string(CameraKind k);

enum class CameraErrc : std::uint8_t {
  bad_uri,         // malformed URI or option value
  unknown_scheme,  // not one of the schemes above
  missing_source,  // the file, folder or device does not exist
  open_failed,     // it exists but the backend cannot open it
  no_frames,       // opened (or listed) but holds no frame
  timeout,         // no frame within timeout_ms
  end_of_stream,   // a file or folder ran out (and loop is off)
  read_failed,     // a frame could not be decoded
  sim_config,      // sim: config missing, malformed or invalid
};
[[nodiscard]] std::string_view to_string(CameraErrc e);

struct CameraError {
  CameraErrc code = CameraErrc::bad_uri;
  std::string uri;     // the URI as given
  std::string detail;  // the cause, naming the path, option or field
  // "camera 'file:/x.avi': missing source: /x.avi does not exist"
  [[nodiscard]] std::string message() const;
};

struct CameraInfo {
  CameraKind kind = CameraKind::sim;
  std::string uri;
  int width_px = 0;
  int height_px = 0;
  double fps = 0.0;
  double hfov_deg = 0.0;  // horizontal field of view when the source knows it (sim, crop), else 0
};

// Where the gimbal points. Same convention as skytrack::gimbal: pan positive right, tilt positive up.
struct Pointing {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};
// Asked once per frame with that frame's capture_time; the payload connects the gimbal backend to it.
using PointingSource = std::function<Pointing(MonoTime)>;

enum class Pacing : std::uint8_t {
  realtime,  // frames at the source's fps against the injected clock; a late reader gets the frame
             // that is due now (earlier ones are skipped, as a live camera would)
  fast,      // every frame, as fast as they are asked for (tests, offline runs)
};

// Where a crop: frame's window lay in its source frame.
struct CropWindow {
  std::uint64_t frame_id = 0;
  std::uint64_t source_index = 0;  // 0-based frame index in the source (wraps when looping)
  cv::Rect window_px;              // in source pixels
  cv::Size source_size;
};

struct CameraOptions {
  Pacing pacing = Pacing::realtime;  // query: pace=realtime|fast
  int timeout_ms = 1000;             // open and each read; query: timeout_ms=
  bool loop = false;                 // files and folders start over at the end; query: loop=0|1
  double fps = 0.0;         // 0: the source's own (video), 30 (folders), the sim config's; query: fps=
  bool grey = false;        // deliver CV_8UC1; query: grey=0|1
  int crop_width_px = 640;  // crop: window size; query: width=, height=
  int crop_height_px = 480;
  double crop_source_hfov_deg =
      60.0;  // crop: field of view across the whole source width; query: source_hfov_deg=
  std::optional<std::uint64_t> sim_seed;  // sim: replaces the config's seed; query: seed=
  std::function<void(std::uint64_t frame_id, const sim::GroundTruth&)> on_sim_truth;  // every rendered frame
  std::function<void(const CropWindow&)> on_crop_window;                              // every crop: frame
};

class Camera {
 public:
  virtual ~Camera() = default;
  // The next frame, waiting at most timeout_ms (and, in realtime pacing, until it is due).
  [[nodiscard]] virtual expected<Frame, CameraError> read() = 0;
  [[nodiscard]] virtual CameraInfo info() const = 0;
};

// The one factory. `pointing` drives sim: and crop: (absent: they look straight ahead/down);
// `clock` must outlive the camera. Errors name the URI and the cause; nothing blocks past the timeout.
[[nodiscard]] expected<std::unique_ptr<Camera>, CameraError> open_camera(std::string_view uri,
                                                                         const CameraOptions& options,
                                                                         const Clock& clock,
                                                                         PointingSource pointing = {});

}  // namespace skytrack::camera
