#pragma once
// Frame sources addressed by stream index (0, 1, 2, ... increasing; skipped indices are not decoded
// where the format allows it), for files and folders. With loop on, stream index n maps to source
// frame n mod length.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/videoio.hpp>
#include <skytrack/camera/camera.hpp>
#include <string>
#include <vector>

namespace skytrack::camera::detail {

class IndexedSource {
 public:
  virtual ~IndexedSource() = default;
  // Frame n (n never decreases between calls). BGR.
  [[nodiscard]] virtual expected<cv::Mat, CameraError> frame(std::uint64_t n) = 0;
  [[nodiscard]] virtual std::uint64_t last_source_index() const = 0;
  [[nodiscard]] virtual cv::Size size() const = 0;
  [[nodiscard]] virtual double native_fps() const = 0;  // 0 when the source has none
};

// Opens file:PATH (FFmpeg backend with timeouts) or file:PATTERN with a printf-style %d (OpenCV's
// image-sequence backend). The first frame is decoded at open so an empty or broken file fails here.
[[nodiscard]] expected<std::unique_ptr<IndexedSource>, CameraError> open_video(const std::string& path,
                                                                               const std::string& uri,
                                                                               int timeout_ms, bool loop);

// images:DIR: *.jpg, *.jpeg, *.png, *.bmp (any case) in name order.
[[nodiscard]] expected<std::unique_ptr<IndexedSource>, CameraError> open_folder(const std::string& dir,
                                                                                const std::string& uri,
                                                                                bool loop);

}  // namespace skytrack::camera::detail
