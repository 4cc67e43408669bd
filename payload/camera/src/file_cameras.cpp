// file:, images: and crop: cameras: an IndexedSource paced by a Pacer.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "cameras.hpp"
#include "pacer.hpp"

namespace skytrack::camera::detail {
namespace {

// Folders, and videos that state no rate, play at this many frames per second unless fps= is given.
constexpr double kDefaultFps = 30.0;

double source_fps(const IndexedSource& s, const CameraOptions& o) {
  if (o.fps > 0) return o.fps;
  return s.native_fps() > 0 ? s.native_fps() : kDefaultFps;
}

cv::Mat finish(cv::Mat image, bool grey) {
  if (!grey) return image;
  cv::Mat g;
  cv::cvtColor(image, g, cv::COLOR_BGR2GRAY);
  return g;
}

// The frame that is due now (the pacer says which) read from the source, with its index.
struct DueFrame {
  std::uint64_t index = 0;
  cv::Mat image;
};
expected<DueFrame, CameraError> next_due(Pacer& pacer, IndexedSource& source, const std::string& uri) {
  const auto n = pacer.next();
  if (!n) return unexpected(CameraError{CameraErrc::timeout, uri, "the clock did not reach the next frame's time"});
  auto image = source.frame(*n);
  if (!image) return unexpected(image.error());
  return DueFrame{*n, std::move(*image)};
}

class SourceCamera final : public Camera {
 public:
  SourceCamera(CameraKind kind, std::string uri, std::unique_ptr<IndexedSource> source,
               const CameraOptions& o, const Clock& clock)
      : kind_{kind},
        uri_{std::move(uri)},
        source_{std::move(source)},
        grey_{o.grey},
        pacer_{clock, o.pacing, source_fps(*source_, o), o.timeout_ms} {}

  expected<Frame, CameraError> read() override {
    auto due = next_due(pacer_, *source_, uri_);
    if (!due) return unexpected(due.error());
    const auto n = due->index;
    return Frame{n + 1, pacer_.capture_time(n), pacer_.capture_wall(n), finish(std::move(due->image), grey_)};
  }

  CameraInfo info() const override {
    return {kind_, uri_, source_->size().width, source_->size().height, pacer_.fps(), 0.0};
  }

 private:
  CameraKind kind_;
  std::string uri_;
  std::unique_ptr<IndexedSource> source_;
  bool grey_;
  Pacer pacer_;
};

// A window over each source frame, centred at the point the pointing looks at: the source is taken
// as a pinhole image spanning source_hfov_deg across its width, so pan/tilt map to pixels through
// its focal length f = (W/2) / tan(hfov/2): x = W/2 + f tan(pan), y = H/2 - f tan(tilt) (tilt up
// moves the window up). The window stops at the source's edges, like a gimbal at its stops.
class CropCamera final : public Camera {
 public:
  CropCamera(std::string uri, std::unique_ptr<IndexedSource> source, const CameraOptions& o,
             const Clock& clock, PointingSource pointing)
      : uri_{std::move(uri)},
        source_{std::move(source)},
        pointing_{std::move(pointing)},
        on_window_{o.on_crop_window},
        grey_{o.grey},
        window_{std::min(o.crop_width_px, source_->size().width),
                std::min(o.crop_height_px, source_->size().height)},
        f_px_{source_->size().width / 2.0 / std::tan(o.crop_source_hfov_deg * std::numbers::pi / 360.0)},
        pacer_{clock, o.pacing, source_fps(*source_, o), o.timeout_ms} {}

  expected<Frame, CameraError> read() override {
    auto due = next_due(pacer_, *source_, uri_);
    if (!due) return unexpected(due.error());
    const auto n = due->index;
    const cv::Mat& image = due->image;
    const MonoTime t = pacer_.capture_time(n);
    const Pointing p = pointing_ ? pointing_(t) : Pointing{};
    const cv::Size src = image.size();
    const double cx = src.width / 2.0 + f_px_ * std::tan(p.pan_rad);
    const double cy = src.height / 2.0 - f_px_ * std::tan(p.tilt_rad);
    const int w = std::min(window_.width, src.width);
    const int h = std::min(window_.height, src.height);
    const cv::Rect rect{std::clamp(static_cast<int>(std::lround(cx - w / 2.0)), 0, src.width - w),
                        std::clamp(static_cast<int>(std::lround(cy - h / 2.0)), 0, src.height - h), w, h};
    Frame f{n + 1, t, pacer_.capture_wall(n), finish(image(rect).clone(), grey_)};
    if (on_window_) on_window_(CropWindow{f.id, source_->last_source_index(), rect, src});
    return f;
  }

  CameraInfo info() const override {
    const double hfov_deg = 2.0 * std::atan(window_.width / 2.0 / f_px_) * 180.0 / std::numbers::pi;
    return {CameraKind::crop, uri_, window_.width, window_.height, pacer_.fps(), hfov_deg};
  }

 private:
  std::string uri_;
  std::unique_ptr<IndexedSource> source_;
  PointingSource pointing_;
  std::function<void(const CropWindow&)> on_window_;
  bool grey_;
  cv::Size window_;
  double f_px_;
  Pacer pacer_;
};

}  // namespace

std::unique_ptr<Camera> make_source_camera(CameraKind kind, std::string uri,
                                           std::unique_ptr<IndexedSource> source,
                                           const CameraOptions& options, const Clock& clock) {
  return std::make_unique<SourceCamera>(kind, std::move(uri), std::move(source), options, clock);
}

std::unique_ptr<Camera> make_crop_camera(std::string uri, std::unique_ptr<IndexedSource> source,
                                         const CameraOptions& options, const Clock& clock,
                                         PointingSource pointing) {
  return std::make_unique<CropCamera>(std::move(uri), std::move(source), options, clock, std::move(pointing));
}

}  // namespace skytrack::camera::detail
