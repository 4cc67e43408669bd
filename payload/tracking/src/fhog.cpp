// FHOG (fhog.hpp), from the TPAMI 2010 paper's sec. 6 and its eq. for the 31-dimensional projection.
#include <skytrack/tracking/detail/fhog.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace skytrack::tracking::detail {
namespace {

constexpr int kSensitive = 18;   // orientations over 360°
constexpr int kInsensitive = 9;  // over 180°
constexpr float kTruncate = 0.2F;
constexpr float kEps = 1e-4F;    // keeps a flat block's normaliser finite
constexpr float kTextureWeight = 0.2357F;  // 1/√18

// The nearest of the 18 orientations of every integer gradient (dx, dy) ∈ [−255, 255]² (8-bit input): the
// best |dot| with the 9 directions 20° apart over 180°, + 9 when the gradient points the other way.
class OrientationTable {
 public:
  OrientationTable() : bins_(static_cast<std::size_t>(kSpan) * kSpan) {
    std::array<double, kInsensitive> c{};
    std::array<double, kInsensitive> s{};
    for (int o = 0; o < kInsensitive; ++o) {
      c[static_cast<std::size_t>(o)] = std::cos(o * std::numbers::pi / kInsensitive);
      s[static_cast<std::size_t>(o)] = std::sin(o * std::numbers::pi / kInsensitive);
    }
    for (int dy = -255; dy <= 255; ++dy) {
      for (int dx = -255; dx <= 255; ++dx) {
        double best = 0.0;
        int at = 0;
        for (int o = 0; o < kInsensitive; ++o) {
          const double dot = c[static_cast<std::size_t>(o)] * dx + s[static_cast<std::size_t>(o)] * dy;
          if (dot > best) {
            best = dot;
            at = o;
          } else if (-dot > best) {
            best = -dot;
            at = o + kInsensitive;
          }
        }
        bins_[index(dx, dy)] = static_cast<std::uint8_t>(at);
      }
    }
  }
  [[nodiscard]] int operator()(int dx, int dy) const { return bins_[index(dx, dy)]; }

 private:
  static constexpr int kSpan = 511;
  static std::size_t index(int dx, int dy) { return static_cast<std::size_t>((dy + 255) * kSpan + dx + 255); }
  std::vector<std::uint8_t> bins_;
};

}  // namespace

void Fhog::compute(const cv::Mat& grey, int cell_px, FeatureMaps& out) {
  const int cells_x = grey.cols / cell_px;
  const int cells_y = grey.rows / cell_px;
  out.resize(kFhogChannels);
  for (cv::Mat& m : out) m.create(cells_y, cells_x, CV_32F);
  if (cells_x < 2 || cells_y < 2 || grey.type() != CV_8UC1) {
    for (cv::Mat& m : out) m.setTo(0.0F);
    return;
  }
  vote(grey, cell_px, cells_x, cells_y);
  normalise(cells_x, cells_y, out);
}

void Fhog::vote(const cv::Mat& grey, int cell_px, int cells_x, int cells_y) {
  static const OrientationTable orientation;
  // hist_ has a cell of margin on each side so the bilinear votes need no bounds checks.
  const int stride = (cells_x + 2) * kSensitive;
  hist_.create(cells_y + 2, stride, CV_32F);
  hist_.setTo(0.0F);
  row_.create(1, stride, CV_32F);
  // Per column: the left cell of its bilinear pair (+1 for the margin) and the right cell's weight.
  const int w = cells_x * cell_px;
  const int h = cells_y * cell_px;
  const float inv_cell = 1.0F / static_cast<float>(cell_px);
  cell_of_x_.resize(static_cast<std::size_t>(w));
  weight_of_x_.resize(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) {
    const float xp = (static_cast<float>(x) + 0.5F) * inv_cell - 0.5F;
    const int ix = static_cast<int>(std::floor(xp));
    cell_of_x_[static_cast<std::size_t>(x)] = (ix + 1) * kSensitive;
    weight_of_x_[static_cast<std::size_t>(x)] = xp - static_cast<float>(ix);
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* up = grey.ptr<std::uint8_t>(std::max(0, y - 1));
    const std::uint8_t* down = grey.ptr<std::uint8_t>(std::min(grey.rows - 1, y + 1));
    float* votes = row_.ptr<float>(0);
    std::fill(votes, votes + stride, 0.0F);
    for (int x = 0; x < w; ++x) {
      const int dx = static_cast<int>(row[std::min(grey.cols - 1, x + 1)]) - row[std::max(0, x - 1)];
      const int dy = static_cast<int>(down[x]) - up[x];
      if (dx == 0 && dy == 0) continue;
      const float mag = std::sqrt(static_cast<float>(dx * dx + dy * dy));
      const int o = orientation(dx, dy);
      const float wx1 = weight_of_x_[static_cast<std::size_t>(x)];
      float* v = votes + cell_of_x_[static_cast<std::size_t>(x)] + o;
      v[0] += (1.0F - wx1) * mag;
      v[kSensitive] += wx1 * mag;
    }
    // The row's votes into its two cell rows (+1 for the margin).
    const float yp = (static_cast<float>(y) + 0.5F) * inv_cell - 0.5F;
    const int iy = static_cast<int>(std::floor(yp));
    const float wy1 = yp - static_cast<float>(iy);
    float* top = hist_.ptr<float>(iy + 1);
    float* bottom = hist_.ptr<float>(iy + 2);
    for (int i = 0; i < stride; ++i) {
      top[i] += (1.0F - wy1) * votes[i];
      bottom[i] += wy1 * votes[i];
    }
  }
}

void Fhog::normalise(int cells_x, int cells_y, FeatureMaps& out) {
  // Energy of each cell's contrast-insensitive histogram.
  energy_.create(cells_y, cells_x, CV_32F);
  for (int cy = 0; cy < cells_y; ++cy) {
    const float* hr = hist_.ptr<float>(cy + 1) + kSensitive;
    float* er = energy_.ptr<float>(cy);
    for (int cx = 0; cx < cells_x; ++cx) {
      const float* c = hr + cx * kSensitive;
      float e = 0.0F;
      for (int o = 0; o < kInsensitive; ++o) {
        const float v = c[o] + c[o + kInsensitive];
        e += v * v;
      }
      er[cx] = e;
    }
  }

  const auto block = [&](int bx, int by) {  // 1/‖2x2 block at (bx, by)‖, the block kept inside
    bx = std::clamp(bx, 0, cells_x - 2);
    by = std::clamp(by, 0, cells_y - 2);
    const float s = energy_.at<float>(by, bx) + energy_.at<float>(by, bx + 1) + energy_.at<float>(by + 1, bx) +
                    energy_.at<float>(by + 1, bx + 1);
    return 1.0F / std::sqrt(s + kEps);
  };
  for (int cy = 0; cy < cells_y; ++cy) {
    for (int cx = 0; cx < cells_x; ++cx) {
      const std::array<float, 4> n{block(cx - 1, cy - 1), block(cx, cy - 1), block(cx - 1, cy), block(cx, cy)};
      const float* c = hist_.ptr<float>(cy + 1) + (cx + 1) * kSensitive;
      std::array<float, 4> texture{};
      for (int o = 0; o < kSensitive; ++o) {
        float sum = 0.0F;
        for (std::size_t k = 0; k < 4; ++k) {
          const float v = std::min(c[o] * n[k], kTruncate);
          sum += v;
          texture[k] += v;
        }
        out[static_cast<std::size_t>(o)].at<float>(cy, cx) = 0.5F * sum;
      }
      for (int o = 0; o < kInsensitive; ++o) {
        const float v = c[o] + c[o + kInsensitive];
        float sum = 0.0F;
        for (std::size_t k = 0; k < 4; ++k) sum += std::min(v * n[k], kTruncate);
        out[static_cast<std::size_t>(kSensitive + o)].at<float>(cy, cx) = 0.5F * sum;
      }
      for (std::size_t k = 0; k < 4; ++k)
        out[static_cast<std::size_t>(kSensitive + kInsensitive) + k].at<float>(cy, cx) = kTextureWeight * texture[k];
    }
  }
}

}  // namespace skytrack::tracking::detail
