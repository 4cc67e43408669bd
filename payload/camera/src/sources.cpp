#include "sources.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include <skytrack/shared/image_header.hpp>
#include <skytrack/sim/config.hpp>

namespace skytrack::camera::detail {
namespace {

CameraError err(CameraErrc code, const std::string& uri, std::string detail) {
  return CameraError{code, uri, std::move(detail)};
}

// The largest frame a camera here may deliver, as for a simulated camera (36 MiB a BGR frame): a frame file
// or a video stream claiming more is refused from its header, before anything is decoded for it.
constexpr ImageLimit kFrameLimit{static_cast<std::uint32_t>(sim::kMaxSimCameraSidePx),
                                 static_cast<std::uint32_t>(sim::kMaxSimCameraSidePx),
                                 static_cast<std::uint64_t>(sim::kMaxSimCameraPixels)};

// A folder's frame file within kFrameLimit and the size of the folder's first frame (`want`, when known).
expected<cv::Size, std::string> check_frame_file(const std::string& path, std::optional<cv::Size> want) {
  const auto size = check_image_file(path, kFrameLimit);
  if (!size) return unexpected(size.error());
  const cv::Size got{static_cast<int>(size->width_px), static_cast<int>(size->height_px)};
  if (want && got != *want) {
    return unexpected(path + ": " + std::to_string(got.width) + " x " + std::to_string(got.height) +
                      " px, the folder's first frame is " + std::to_string(want->width) + " x " +
                      std::to_string(want->height));
  }
  return got;
}

class VideoSource final : public IndexedSource {
 public:
  VideoSource(std::string path, std::string uri, int api, int timeout_ms, bool loop)
      : path_{std::move(path)}, uri_{std::move(uri)}, api_{api}, timeout_ms_{timeout_ms}, loop_{loop} {}

  [[nodiscard]] expected<void, CameraError> open() {
    if (!reopen()) return unexpected(err(CameraErrc::open_failed, uri_, "OpenCV cannot open " + path_));
    // The container's frame size, before the first frame is decoded (0 when the backend cannot say).
    const double w = cap_.get(cv::CAP_PROP_FRAME_WIDTH);
    const double h = cap_.get(cv::CAP_PROP_FRAME_HEIGHT);
    if (w > kFrameLimit.max_width_px || h > kFrameLimit.max_height_px || w * h > static_cast<double>(kFrameLimit.max_pixels)) {
      return unexpected(err(CameraErrc::open_failed, uri_,
                            path_ + ": " + std::to_string(std::lround(w)) + " x " + std::to_string(std::lround(h)) +
                                " px frames, more than the limit of " + std::to_string(kFrameLimit.max_width_px) +
                                " x " + std::to_string(kFrameLimit.max_height_px) + " px, " +
                                std::to_string(kFrameLimit.max_pixels) + " pixels"));
    }
    cv::Mat first;
    if (!cap_.read(first) || first.empty()) {
      return unexpected(err(CameraErrc::no_frames, uri_, path_ + " opened but delivered no frame"));
    }
    pending_ = std::move(first);
    size_ = pending_.size();
    const double fps = cap_.get(cv::CAP_PROP_FPS);
    fps_ = std::isfinite(fps) && fps > 0 && fps <= 1000 ? fps : 0.0;
    return {};
  }

  expected<cv::Mat, CameraError> frame(std::uint64_t n) override {
    while (true) {
      if (!pending_.empty()) {
        if (next_stream_ == n) {
          ++next_stream_;
          last_source_ = source_pos_++;
          return std::move(pending_);
        }
        pending_.release();  // decoded but skipped: a slow reader in realtime pacing
        ++next_stream_;
        ++source_pos_;
      }
      // Skip up to n without decoding (grab only), then decode n.
      bool ok = true;
      while (ok && next_stream_ < n) {
        ok = cap_.grab();
        if (ok) {
          ++next_stream_;
          ++source_pos_;
        }
      }
      if (ok) ok = cap_.read(pending_) && !pending_.empty();
      if (ok) continue;
      if (const double count = cap_.get(cv::CAP_PROP_FRAME_COUNT);
          count > 0 && static_cast<double>(source_pos_) + 1 < count) {
        // Short of the stated length: a decode failure or FFmpeg's read timeout, not the end.
        return unexpected(err(CameraErrc::read_failed, uri_,
                              "cannot decode frame " + std::to_string(source_pos_) + " of " +
                                  std::to_string(static_cast<long long>(count)) + " in " + path_ +
                                  " within " + std::to_string(timeout_ms_) + " ms"));
      }
      if (!loop_) return unexpected(err(CameraErrc::end_of_stream, uri_, "no more frames in " + path_));
      if (source_pos_ == 0) return unexpected(err(CameraErrc::read_failed, uri_, "cannot decode " + path_));
      if (!reopen())
        return unexpected(err(CameraErrc::open_failed, uri_, "cannot reopen " + path_ + " to loop"));
      source_pos_ = 0;
      if (!cap_.read(pending_) || pending_.empty()) {
        return unexpected(err(CameraErrc::read_failed, uri_, "no frame after reopening " + path_));
      }
    }
  }

  [[nodiscard]] std::uint64_t last_source_index() const override { return last_source_; }
  [[nodiscard]] cv::Size size() const override { return size_; }
  [[nodiscard]] double native_fps() const override { return fps_; }

 private:
  bool reopen() {
    cap_.release();
    if (api_ == cv::CAP_FFMPEG) {
      const std::vector<int> params{cv::CAP_PROP_OPEN_TIMEOUT_MSEC, timeout_ms_,
                                    cv::CAP_PROP_READ_TIMEOUT_MSEC, timeout_ms_};
      return cap_.open(path_, api_, params) && cap_.isOpened();
    }
    return cap_.open(path_, api_) && cap_.isOpened();
  }

  std::string path_;
  std::string uri_;
  int api_;
  int timeout_ms_;
  bool loop_;
  cv::VideoCapture cap_;
  cv::Mat pending_;                // decoded, belongs to stream index next_stream_
  std::uint64_t next_stream_ = 0;  // stream index of the next frame the decoder yields
  std::uint64_t source_pos_ = 0;   // its index in the file
  std::uint64_t last_source_ = 0;
  cv::Size size_;
  double fps_ = 0.0;
};

class FolderSource final : public IndexedSource {
 public:
  FolderSource(std::vector<std::string> files, std::string uri, bool loop, cv::Size size)
      : files_{std::move(files)}, uri_{std::move(uri)}, loop_{loop}, size_{size} {}

  expected<cv::Mat, CameraError> frame(std::uint64_t n) override {
    if (n >= files_.size() && !loop_) {
      return unexpected(
          err(CameraErrc::end_of_stream, uri_, "all " + std::to_string(files_.size()) + " frames read"));
    }
    last_ = n % files_.size();
    const std::string& path = files_[last_];
    const auto gone = [&] {
      std::error_code ec;
      return !std::filesystem::exists(path, ec);
    };
    if (auto ok = check_frame_file(path, size_); !ok) {
      return unexpected(err(CameraErrc::read_failed, uri_, gone() ? "frame file gone: " + path : ok.error()));
    }
    cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    if (image.empty()) {
      return unexpected(err(CameraErrc::read_failed, uri_, (gone() ? "frame file gone: " : "cannot decode ") + path));
    }
    return image;
  }
  [[nodiscard]] std::uint64_t last_source_index() const override { return last_; }
  [[nodiscard]] cv::Size size() const override { return size_; }
  [[nodiscard]] double native_fps() const override { return 0.0; }

 private:
  std::vector<std::string> files_;
  std::string uri_;
  bool loop_;
  cv::Size size_;
  std::uint64_t last_ = 0;
};

bool is_frame_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp";
}

}  // namespace

expected<std::unique_ptr<IndexedSource>, CameraError> open_video(const std::string& path,
                                                                 const std::string& uri, int timeout_ms,
                                                                 bool loop) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool pattern = path.find('%') != std::string::npos;
  if (pattern) {
    const fs::path dir = fs::path{path}.parent_path();
    if (!dir.empty() && !fs::is_directory(dir, ec)) {
      return unexpected(
          err(CameraErrc::missing_source, uri, "folder " + dir.string() + " of the pattern does not exist"));
    }
  } else if (!fs::exists(path, ec)) {
    return unexpected(err(CameraErrc::missing_source, uri, path + " does not exist"));
  } else if (!fs::is_regular_file(path, ec)) {
    return unexpected(err(CameraErrc::open_failed, uri, path + " is not a regular file"));
  }
  auto source =
      std::make_unique<VideoSource>(path, uri, pattern ? cv::CAP_IMAGES : cv::CAP_FFMPEG, timeout_ms, loop);
  if (auto r = source->open(); !r) return unexpected(r.error());
  return std::unique_ptr<IndexedSource>{std::move(source)};
}

expected<std::unique_ptr<IndexedSource>, CameraError> open_folder(const std::string& dir,
                                                                  const std::string& uri, bool loop) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec))
    return unexpected(err(CameraErrc::missing_source, uri, "folder " + dir + " does not exist"));
  if (!fs::is_directory(dir, ec))
    return unexpected(err(CameraErrc::open_failed, uri, dir + " is not a folder"));
  std::vector<std::string> files;
  for (fs::directory_iterator it{dir, ec}, end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_frame_file(it->path())) files.push_back(it->path().string());
  }
  if (ec) return unexpected(err(CameraErrc::open_failed, uri, "cannot list " + dir + ": " + ec.message()));
  if (files.empty()) {
    return unexpected(
        err(CameraErrc::no_frames, uri, "folder " + dir + " holds no .jpg/.jpeg/.png/.bmp frame"));
  }
  std::sort(files.begin(), files.end());
  if (auto ok = check_frame_file(files.front(), std::nullopt); !ok) {
    return unexpected(err(CameraErrc::open_failed, uri, ok.error()));
  }
  const cv::Mat first = cv::imread(files.front(), cv::IMREAD_COLOR);
  if (first.empty()) return unexpected(err(CameraErrc::read_failed, uri, "cannot decode " + files.front()));
  return std::unique_ptr<IndexedSource>{
      std::make_unique<FolderSource>(std::move(files), uri, loop, first.size())};
}

}  // namespace skytrack::camera::detail
