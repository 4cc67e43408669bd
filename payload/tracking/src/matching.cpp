#include <skytrack/tracking/detail/matching.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <numbers>

namespace skytrack::tracking::detail {

void zncc_map(const cv::Mat& image, const cv::Mat& templ, cv::Mat& result) {
  cv::matchTemplate(image, templ, result, cv::TM_CCOEFF_NORMED);
}

void BlockZncc::configure(cv::Size window, cv::Size templ, int n, int slots) {
  n = std::clamp(n, 1, std::max(1, std::min(templ.width, templ.height) / 2));
  slots = std::max(1, slots);
  if (window == window_ && templ == templ_ && n == n_ && static_cast<std::size_t>(slots) == slots_.size()) return;
  window_ = window;
  templ_ = templ;
  n_ = n;
  slots_.resize(static_cast<std::size_t>(slots));
  dft_ = {cv::getOptimalDFTSize(window.width), cv::getOptimalDFTSize(window.height)};
  rects_.clear();
  for (int by = 0; by < n; ++by)
    for (int bx = 0; bx < n; ++bx) {
      const int x0 = templ.width * bx / n;
      const int y0 = templ.height * by / n;
      rects_.emplace_back(x0, y0, templ.width * (bx + 1) / n - x0, templ.height * (by + 1) / n - y0);
    }
  for (Slot& slot : slots_) slot.valid = false;
  padded_.create(dft_, CV_32FC1);
}

std::size_t BlockZncc::spectra_bytes(cv::Size window, int n, int slots) {
  const std::size_t dft_area = static_cast<std::size_t>(cv::getOptimalDFTSize(window.width)) *
                               static_cast<std::size_t>(cv::getOptimalDFTSize(window.height));
  return dft_area * sizeof(float) * static_cast<std::size_t>(n) * static_cast<std::size_t>(n) *
         static_cast<std::size_t>(std::max(1, slots));
}

void BlockZncc::set_template(int slot_index, const cv::Mat& templ, std::uint64_t version) {
  if (slots_.empty()) return;
  Slot& slot = slots_[static_cast<std::size_t>(std::clamp(slot_index, 0, static_cast<int>(slots_.size()) - 1))];
  if (slot.valid && slot.version == version) return;
  slot.spectra.resize(rects_.size());
  slot.blocks.resize(rects_.size());
  for (std::size_t b = 0; b < rects_.size(); ++b) {
    const cv::Rect& r = rects_[b];
    cv::Scalar mean;
    cv::Scalar sd;
    cv::meanStdDev(templ(r), mean, sd);
    slot.blocks[b] = {r, sd[0] * std::sqrt(static_cast<double>(r.area()))};
    padded_.setTo(0.0F);
    cv::Mat at_origin = padded_(cv::Rect(0, 0, r.width, r.height));
    templ(r).convertTo(at_origin, CV_32F, 1.0, -mean[0]);
    cv::dft(padded_, slot.spectra[b], 0, r.height);
  }
  slot.version = version;
  slot.valid = true;
}

void BlockZncc::set_window(const cv::Mat& window) {
  padded_.setTo(0.0F);
  cv::Mat inside = padded_(cv::Rect(0, 0, window.cols, window.rows));
  window.convertTo(inside, CV_32F);
  cv::dft(padded_, window_spec_, 0, window.rows);
  cv::integral(window, sum_, sqsum_, CV_64F, CV_64F);
  // 1 / sqrt(Σ (W − μ_W)²) under each block at each position: the window's part of every template's
  // ZNCC, made once here rather than once a template in map(). 0 where the window is flat there.
  const cv::Size rsize(window_.width - templ_.width + 1, window_.height - templ_.height + 1);
  inv_norm_.resize(rects_.size());
  for (std::size_t b = 0; b < rects_.size(); ++b) {
    const cv::Rect& r = rects_[b];
    const double area = r.area();
    inv_norm_[b].create(rsize, CV_32FC1);
    for (int y = 0; y < rsize.height; ++y) {
      const int wy = y + r.y;
      const double* s0 = sum_.ptr<double>(wy);
      const double* s1 = sum_.ptr<double>(wy + r.height);
      const double* q0 = sqsum_.ptr<double>(wy);
      const double* q1 = sqsum_.ptr<double>(wy + r.height);
      float* out = inv_norm_[b].ptr<float>(y);
      for (int x = 0; x < rsize.width; ++x) {
        const int x0 = x + r.x;
        const int x1 = x0 + r.width;
        const double s = s1[x1] - s1[x0] - s0[x1] + s0[x0];
        const double q = q1[x1] - q1[x0] - q0[x1] + q0[x0];
        const double var = q - s * s / area;
        out[x] = var > 1e-6 * area ? static_cast<float>(1.0 / std::sqrt(var)) : 0.0F;
      }
    }
  }
}

void BlockZncc::map(int slot_index, cv::Mat& result) {
  const cv::Size rsize(window_.width - templ_.width + 1, window_.height - templ_.height + 1);
  result.create(rsize, CV_32FC1);
  result.setTo(0.0F);
  if (slots_.empty()) return;
  const Slot& slot = slots_[static_cast<std::size_t>(std::clamp(slot_index, 0, static_cast<int>(slots_.size()) - 1))];
  if (!slot.valid) return;
  const float scale = 1.0F / static_cast<float>(slot.blocks.size());
  for (std::size_t b = 0; b < slot.blocks.size(); ++b) {
    const Block& block = slot.blocks[b];
    if (block.norm <= 1e-9) continue;  // a flat block scores 0 everywhere, as matchTemplate's
    // corr(p) = Σ_q W(p + q) (T(q) − μ) over the block at the origin: read at p + block offset.
    cv::mulSpectrums(window_spec_, slot.spectra[b], product_, 0, true);
    cv::dft(product_, corr_, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT,
            block.rect.y + rsize.height);
    const float inv_t = static_cast<float>(1.0 / block.norm);
    for (int y = 0; y < rsize.height; ++y) {
      const float* c = corr_.ptr<float>(y + block.rect.y) + block.rect.x;
      const float* inv_w = inv_norm_[b].ptr<float>(y);
      float* out = result.ptr<float>(y);
      for (int x = 0; x < rsize.width; ++x) out[x] += scale * std::clamp(c[x] * inv_w[x] * inv_t, -1.0F, 1.0F);
    }
  }
}

void zncc_map_blocks(const cv::Mat& image, const cv::Mat& templ, int n, cv::Mat& result) {
  BlockZncc z;
  z.configure(image.size(), templ.size(), n);
  z.set_template(0, templ, 1);
  z.set_window(image);
  z.map(0, result);
}

double stddev(const cv::Mat& image) {
  cv::Scalar mean;
  cv::Scalar sd;
  cv::meanStdDev(image, mean, sd);
  return sd[0];
}

double zncc_same_size(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.empty() || a.type() != CV_8UC1 || b.type() != CV_8UC1) return 0.0;
  double sa = 0.0, sb = 0.0, saa = 0.0, sbb = 0.0, sab = 0.0;  // one pass, no allocation
  for (int y = 0; y < a.rows; ++y) {
    const std::uint8_t* pa = a.ptr<std::uint8_t>(y);
    const std::uint8_t* pb = b.ptr<std::uint8_t>(y);
    for (int x = 0; x < a.cols; ++x) {
      const double va = pa[x];
      const double vb = pb[x];
      sa += va;
      sb += vb;
      saa += va * va;
      sbb += vb * vb;
      sab += va * vb;
    }
  }
  const double n = static_cast<double>(a.total());
  const double cov = sab - sa * sb / n;
  const double den = std::sqrt(std::max(0.0, saa - sa * sa / n) * std::max(0.0, sbb - sb * sb / n));
  return den > 1e-9 ? cov / den : 0.0;
}

Peak find_peak(const cv::Mat& map, bool subpixel, bool with_sharpness) {
  Peak peak;
  if (map.empty()) return peak;
  float best = -3.0f;
  cv::Point at{-1, -1};
  for (int y = 0; y < map.rows; ++y) {
    const float* row = map.ptr<float>(y);
    for (int x = 0; x < map.cols; ++x) {
      if (row[x] > best && std::isfinite(row[x])) {
        best = row[x];
        at = {x, y};
      }
    }
  }
  if (at.x < 0) return peak;
  peak.score = std::clamp(static_cast<double>(best), -1.0, 1.0);
  peak.location = cv::Point2d(at);
  auto value = [&](int x, int y) { return static_cast<double>(map.at<float>(y, x)); };
  auto offset = [](double l, double c, double r) {
    const double den = l - 2.0 * c + r;
    if (!std::isfinite(den) || den >= -1e-9) return 0.0;
    return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
  };
  if (subpixel) {
    if (at.x > 0 && at.x + 1 < map.cols)
      peak.location.x += offset(value(at.x - 1, at.y), best, value(at.x + 1, at.y));
    if (at.y > 0 && at.y + 1 < map.rows)
      peak.location.y += offset(value(at.x, at.y - 1), best, value(at.x, at.y + 1));
  }
  if (with_sharpness) {
    cv::Scalar mean;
    cv::Scalar sd;
    cv::meanStdDev(map, mean, sd);
    peak.sharpness = sd[0] > 1e-9 ? (peak.score - mean[0]) / sd[0] : 0.0;
  }
  return peak;
}

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

cv::Matx23d model_to_frame(cv::Point2d c, double angle_deg, double k, cv::Size size) {
  const double a = angle_deg * kDegToRad;
  const double kc = k * std::cos(a);
  const double ks = k * std::sin(a);
  // p = c + k·H(α)(q − q_c) in continuous coordinates; index = continuous − 0.5 on both sides.
  const double qx = 0.5 - 0.5 * size.width;   // (q_index + 0.5) − q_c, the part without q_index
  const double qy = 0.5 - 0.5 * size.height;
  return {kc, ks, c.x - 0.5 + kc * qx + ks * qy,  //
          -ks, kc, c.y - 0.5 - ks * qx + kc * qy};
}

void sample(const cv::Mat& grey, cv::Point2d c, double angle_deg, double k, cv::Size size, cv::Mat& out) {
  cv::Matx23d M = model_to_frame(c, angle_deg, k, size);
  const cv::Mat header(2, 3, CV_64F, M.val);  // a header on M: no allocation per call
  cv::warpAffine(grey, out, header, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
}

cv::Point2d to_frame(cv::Point2d c, double angle_deg, double k, cv::Point2d d) {
  const double a = angle_deg * kDegToRad;
  return {c.x + k * (std::cos(a) * d.x + std::sin(a) * d.y), c.y + k * (-std::sin(a) * d.x + std::cos(a) * d.y)};
}

std::vector<cv::Mat> rotated_copies_zero_corners(const cv::Mat& templ, int n) {
  std::vector<cv::Mat> copies;
  copies.reserve(static_cast<std::size_t>(n));
  const cv::Point2f centre(0.5f * static_cast<float>(templ.cols - 1), 0.5f * static_cast<float>(templ.rows - 1));
  for (int i = 0; i < n; ++i) {
    const double angle = 360.0 * i / n;
    if (i == 0) {
      copies.push_back(templ.clone());
      continue;
    }
    cv::Mat copy;
    cv::warpAffine(templ, copy, cv::getRotationMatrix2D(centre, angle, 1.0), templ.size(), cv::INTER_LINEAR,
                   cv::BORDER_CONSTANT, cv::Scalar(0));
    copies.push_back(copy);
  }
  return copies;
}

std::vector<cv::Mat> rotated_copies_context(const cv::Mat& grey, cv::Point2d c, double k, cv::Size model_size,
                                            int n) {
  std::vector<cv::Mat> copies;
  copies.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    cv::Mat copy;
    // The target turned by +α looks like the frame sampled with H(−α) around it.
    sample(grey, c, -360.0 * i / n, k, model_size, copy);
    copies.push_back(copy);
  }
  return copies;
}

}  // namespace skytrack::tracking::detail
