// Staple's colour histograms and their per-pixel object likelihood (colour_model.hpp).
#include <skytrack/tracking/detail/colour_model.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <bit>
#include <cmath>

namespace skytrack::tracking::detail {

void ColourModel::configure(int bins, int channels) {
  bins_ = std::clamp(static_cast<int>(std::bit_floor(static_cast<unsigned>(std::clamp(bins, 2, 256)))), 2, 256);
  channels_ = channels == 1 ? 1 : 3;
  shift_ = 8 - std::countr_zero(static_cast<unsigned>(bins_));
  const std::size_t n = channels_ == 1 ? static_cast<std::size_t>(bins_)
                                       : static_cast<std::size_t>(bins_) * static_cast<std::size_t>(bins_ * bins_);
  fg_.assign(n, 0.0F);
  bg_.assign(n, 0.0F);
  fg_new_.assign(n, 0.0F);
  bg_new_.assign(n, 0.0F);
  trained_ = false;
}

int ColourModel::bin(const std::uint8_t* px) const {
  if (channels_ == 1) return px[0] >> shift_;
  return ((px[0] >> shift_) * bins_ + (px[1] >> shift_)) * bins_ + (px[2] >> shift_);
}

// Normalised histogram of `area` minus `hole` (hole may be empty).
void ColourModel::count(const cv::Mat& patch, const cv::Rect& area, const cv::Rect& hole,
                        std::vector<float>& hist) const {
  std::fill(hist.begin(), hist.end(), 0.0F);
  const cv::Rect a = area & cv::Rect(0, 0, patch.cols, patch.rows);
  std::size_t n = 0;
  for (int y = a.y; y < a.y + a.height; ++y) {
    const std::uint8_t* row = patch.ptr<std::uint8_t>(y);
    for (int x = a.x; x < a.x + a.width; ++x) {
      if (hole.contains({x, y})) continue;
      hist[static_cast<std::size_t>(bin(row + x * channels_))] += 1.0F;
      ++n;
    }
  }
  if (n == 0) return;
  const float inv = 1.0F / static_cast<float>(n);
  for (float& v : hist) v *= inv;
}

void ColourModel::train(const cv::Mat& patch, const cv::Rect& target, const cv::Rect& inner, double rate) {
  if (patch.empty() || patch.channels() != channels_ || patch.depth() != CV_8U) return;
  count(patch, inner, cv::Rect(), fg_new_);
  count(patch, cv::Rect(0, 0, patch.cols, patch.rows), target, bg_new_);
  const bool replace = !trained_ || rate >= 1.0;
  const auto eta = static_cast<float>(replace ? 1.0 : rate);
  for (std::size_t i = 0; i < fg_.size(); ++i) {
    fg_[i] = (1.0F - eta) * fg_[i] + eta * fg_new_[i];
    bg_[i] = (1.0F - eta) * bg_[i] + eta * bg_new_[i];
  }
  trained_ = true;
}

void ColourModel::likelihood(const cv::Mat& patch, cv::Mat& out) const {
  out.create(patch.size(), CV_32F);
  if (!trained_ || patch.channels() != channels_ || patch.depth() != CV_8U) {
    out.setTo(0.0F);
    return;
  }
  for (int y = 0; y < patch.rows; ++y) {
    const std::uint8_t* row = patch.ptr<std::uint8_t>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < patch.cols; ++x) {
      const auto b = static_cast<std::size_t>(bin(row + x * channels_));
      const float s = fg_[b] + bg_[b];
      o[x] = s > 0.0F ? fg_[b] / s : 0.0F;  // a colour never seen: no evidence either way counts 0
    }
  }
}

void colour_response(const cv::Mat& cell_means, cv::Size2d target_cells, cv::Mat& integral, cv::Mat& out) {
  const int w = cell_means.cols;
  const int h = cell_means.rows;
  out.create(h, w, CV_32F);
  cv::integral(cell_means, integral, CV_64F);
  const int tw = std::clamp(static_cast<int>(std::lround(target_cells.width)), 1, w);
  const int th = std::clamp(static_cast<int>(std::lround(target_cells.height)), 1, h);
  const double inv_area = 1.0 / (static_cast<double>(tw) * th);
  for (int y = 0; y < h; ++y) {
    const int dy = y <= h / 2 ? y : y - h;
    const int y0 = static_cast<int>(std::lround(0.5 * h + dy - 0.5 * th));
    const int ya = std::clamp(y0, 0, h);
    const int yb = std::clamp(y0 + th, 0, h);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      const int dx = x <= w / 2 ? x : x - w;
      const int x0 = static_cast<int>(std::lround(0.5 * w + dx - 0.5 * tw));
      const int xa = std::clamp(x0, 0, w);
      const int xb = std::clamp(x0 + tw, 0, w);
      const double s = integral.at<double>(yb, xb) - integral.at<double>(ya, xb) - integral.at<double>(yb, xa) +
                       integral.at<double>(ya, xa);
      o[x] = static_cast<float>(s * inv_area);
    }
  }
}

}  // namespace skytrack::tracking::detail
