#include "skytrack/gcs/session/overlay.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

namespace skytrack::gcs {

namespace {
void rect(cv::Mat& img, const PixelRect& r, const cv::Scalar& colour) {
  cv::rectangle(img, cv::Rect{r.x, r.y, r.w, r.h}, colour, 1, cv::LINE_8);
}
}  // namespace

void draw_overlay(cv::Mat& bgr, const FrameOverlay& o) {
  if (bgr.empty()) return;
  const cv::Point centre{bgr.cols / 2, bgr.rows / 2};
  const int arm = std::max(3, std::min(bgr.cols, bgr.rows) / 40);
  const cv::Scalar yellow{0, 255, 255}, red{0, 0, 255}, green{0, 255, 0}, purple{255, 0, 200};
  cv::line(bgr, centre - cv::Point{arm, 0}, centre + cv::Point{arm, 0}, yellow, 1);
  cv::line(bgr, centre - cv::Point{0, arm}, centre + cv::Point{0, arm}, yellow, 1);
  if (o.search_window) rect(bgr, *o.search_window, green);
  if (o.track_box) {
    rect(bgr, *o.track_box, red);
    const cv::Point c{o.track_box->x + o.track_box->w / 2, o.track_box->y + o.track_box->h / 2};
    cv::circle(bgr, c, 2, red, cv::FILLED);
    const double a = o.rotation_deg * std::numbers::pi / 180.0;
    const double len = std::max(o.track_box->w, o.track_box->h) / 2.0;
    cv::line(bgr, c, c + cv::Point{static_cast<int>(std::lround(len * std::cos(a))),
                                   static_cast<int>(std::lround(-len * std::sin(a)))}, red, 1);
  }
  if (o.selection) rect(bgr, *o.selection, purple);
  if (!o.caption.empty()) {
    const double scale = std::max(0.35, bgr.cols / 1280.0);
    cv::putText(bgr, o.caption, {4, static_cast<int>(14 * scale / 0.35 * 0.35 + 10)}, cv::FONT_HERSHEY_SIMPLEX,
                scale, yellow, 1, cv::LINE_AA);
  }
}

}  // namespace skytrack::gcs
