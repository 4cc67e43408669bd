#include <skytrack/tracking/detail/patch.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace skytrack::tracking::detail {

void crop_resized(const cv::Mat& image, cv::Point2d centre, cv::Size2d region_px, cv::Size out_size, cv::Mat& out,
                  cv::Mat& scratch) {
  const double kx = region_px.width / out_size.width;   // frame px per output px
  const double ky = region_px.height / out_size.height;
  if (std::max(kx, ky) <= 2.0) {
    // out(q) = image(c + k (q + 0.5 − n/2) − 0.5) in index coordinates (WARP_INVERSE_MAP: dst → src).
    double m[6] = {kx, 0.0, centre.x - 0.5 + kx * (0.5 - 0.5 * out_size.width),
                         0.0, ky, centre.y - 0.5 + ky * (0.5 - 0.5 * out_size.height)};
    const cv::Mat header(2, 3, CV_64F, m);
    cv::warpAffine(image, out, header, out_size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
    return;
  }
  const cv::Rect region(static_cast<int>(std::lround(centre.x - 0.5 * region_px.width)),
                        static_cast<int>(std::lround(centre.y - 0.5 * region_px.height)),
                        std::max(1, static_cast<int>(std::lround(region_px.width))),
                        std::max(1, static_cast<int>(std::lround(region_px.height))));
  const cv::Rect inside = region & cv::Rect(0, 0, image.cols, image.rows);
  if (inside == region) {
    cv::resize(image(region), out, out_size, 0, 0, cv::INTER_AREA);
    return;
  }
  if (inside.empty()) {  // wholly outside: the nearest frame pixel everywhere, as a replicated border is
    const cv::Point p(std::clamp(region.x, 0, image.cols - 1), std::clamp(region.y, 0, image.rows - 1));
    out.create(out_size, image.type());
    out.setTo(image.channels() == 1 ? cv::Scalar(image.at<std::uint8_t>(p))
                                    : cv::Scalar(image.at<cv::Vec3b>(p)[0], image.at<cv::Vec3b>(p)[1],
                                                 image.at<cv::Vec3b>(p)[2]));
    return;
  }
  cv::copyMakeBorder(image(inside), scratch, inside.y - region.y, region.br().y - inside.br().y,
                     inside.x - region.x, region.br().x - inside.br().x, cv::BORDER_REPLICATE);
  cv::resize(scratch, out, out_size, 0, 0, cv::INTER_AREA);
}

}  // namespace skytrack::tracking::detail
