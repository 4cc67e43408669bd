// The multi-channel correlation filter (dcf.hpp) and its response analysis.
#include <skytrack/tracking/detail/dcf.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skytrack::tracking::detail {

std::vector<float> hann(int n) {
  std::vector<float> w(static_cast<std::size_t>(std::max(1, n)));
  for (int i = 0; i < n; ++i)
    w[static_cast<std::size_t>(i)] = static_cast<float>(0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (i + 1) / (n + 1))));
  return w;
}

namespace {

// Adds |X|² of a real 2-D DFT in OpenCV's packed CCS layout to `energy`, laid out like X with each
// value in both slots of its (Re, Im) pair, so that dividing a CCS spectrum by it element-wise divides each
// complex value by a real one. CCS: columns 1.. hold (Re, Im) pairs along the row; column 0, and the last
// column when the width is even, hold them down the column after a lone real value in row 0 (and a lone
// real value in the last row when the height is even).
void add_energy_ccs(const cv::Mat& x, cv::Mat& energy) {
  const int rows = x.rows;
  const int cols = x.cols;
  const int pair_end = cols % 2 == 0 ? cols - 1 : cols;  // exclusive end of the horizontal pairs
  for (int r = 0; r < rows; ++r) {
    const float* p = x.ptr<float>(r);
    float* e = energy.ptr<float>(r);
    for (int c = 1; c + 1 < pair_end; c += 2) {
      const float v = p[c] * p[c] + p[c + 1] * p[c + 1];
      e[c] += v;
      e[c + 1] += v;
    }
  }
  const auto column = [&](int c) {
    energy.at<float>(0, c) += x.at<float>(0, c) * x.at<float>(0, c);
    int r = 1;
    for (; r + 1 < rows; r += 2) {
      const float v = x.at<float>(r, c) * x.at<float>(r, c) + x.at<float>(r + 1, c) * x.at<float>(r + 1, c);
      energy.at<float>(r, c) += v;
      energy.at<float>(r + 1, c) += v;
    }
    if (r < rows) energy.at<float>(r, c) += x.at<float>(r, c) * x.at<float>(r, c);  // even height: Y(M/2, ·)
  };
  column(0);
  if (cols % 2 == 0 && cols > 1) column(cols - 1);
}

}  // namespace

void CorrelationFilter::configure(cv::Size grid, double sigma_cells, double lambda) {
  grid_ = grid;
  lambda_ = lambda;
  trained_ = false;
  const std::vector<float> wx = hann(grid.width);
  const std::vector<float> wy = hann(grid.height);
  window_.create(grid, CV_32F);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x)
      window_.at<float>(y, x) = wy[static_cast<std::size_t>(y)] * wx[static_cast<std::size_t>(x)];
  // The label: a Gaussian centred on shift (0, 0), cyclically.
  cv::Mat label(grid, CV_32F);
  const double s2 = 2.0 * sigma_cells * sigma_cells;
  for (int y = 0; y < grid.height; ++y) {
    const int dy = y <= grid.height / 2 ? y : y - grid.height;
    for (int x = 0; x < grid.width; ++x) {
      const int dx = x <= grid.width / 2 ? x : x - grid.width;
      label.at<float>(y, x) = static_cast<float>(std::exp(-(dx * dx + dy * dy) / s2));
    }
  }
  cv::dft(label, label_spec_);  // CCS, as every spectrum here
  num_.clear();
  den_.create(grid, CV_32F);
  den_lambda_.create(grid, CV_32F);
}

void CorrelationFilter::spectrum(const cv::Mat& channel, cv::Mat& out) {
  cv::multiply(channel, window_, windowed_);
  cv::dft(windowed_, out);
}

void CorrelationFilter::train(const FeatureMaps& x, double rate) {
  if (x.empty() || x.front().size() != grid_) return;
  const bool replace = !trained_ || rate >= 1.0 || num_.size() != x.size();
  if (replace) num_.assign(x.size(), cv::Mat());
  den_new_.create(grid_, CV_32F);
  den_new_.setTo(0.0F);
  const auto eta = static_cast<float>(replace ? 1.0 : rate);
  for (std::size_t l = 0; l < x.size(); ++l) {
    spectrum(x[l], spec_);
    // mulSpectrums(a, b, conjB) = a ⊙ conj(b): G ⊙ conj(X_l) = conj(A_l), what respond() multiplies by.
    cv::mulSpectrums(label_spec_, spec_, product_, 0, true);
    if (replace) {
      product_.copyTo(num_[l]);
    } else {
      cv::addWeighted(num_[l], 1.0F - eta, product_, eta, 0.0, num_[l]);
    }
    add_energy_ccs(spec_, den_new_);
  }
  if (replace) {
    den_new_.copyTo(den_);
  } else {
    cv::addWeighted(den_, 1.0F - eta, den_new_, eta, 0.0, den_);
  }
  cv::add(den_, cv::Scalar::all(lambda_), den_lambda_);
  trained_ = true;
}

void CorrelationFilter::respond(const FeatureMaps& z, cv::Mat& response) {
  response.create(grid_, CV_32F);
  if (!trained_ || z.size() != num_.size() || z.empty() || z.front().size() != grid_) {
    response.setTo(0.0F);
    return;
  }
  acc_.create(grid_, CV_32F);
  acc_.setTo(0.0F);
  for (std::size_t l = 0; l < z.size(); ++l) {
    spectrum(z[l], spec_);
    cv::mulSpectrums(spec_, num_[l], product_, 0, false);  // Z_l ⊙ conj(A_l) (num_ holds conj(A_l))
    acc_ += product_;
  }
  cv::divide(acc_, den_lambda_, acc_);
  cv::dft(acc_, response, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
}

namespace {

// Vertex of the parabola through (−1, l), (0, c), (1, r), within ±0.5.
double vertex(double l, double c, double r) {
  const double den = l - 2.0 * c + r;
  if (!std::isfinite(den) || den >= -1e-12) return 0.0;
  return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
}

}  // namespace

ResponsePeak analyse_response(const cv::Mat& response) {
  ResponsePeak out;
  if (response.empty()) return out;
  double min_v = 0.0;
  double max_v = 0.0;
  cv::Point at;
  cv::minMaxLoc(response, &min_v, &max_v, nullptr, &at);
  const int w = response.cols;
  const int h = response.rows;
  const auto v = [&](int x, int y) { return static_cast<double>(response.at<float>((y + h) % h, (x + w) % w)); };
  double dx = at.x + (w >= 3 ? vertex(v(at.x - 1, at.y), max_v, v(at.x + 1, at.y)) : 0.0);
  double dy = at.y + (h >= 3 ? vertex(v(at.x, at.y - 1), max_v, v(at.x, at.y + 1)) : 0.0);
  if (dx > 0.5 * w) dx -= w;
  if (dy > 0.5 * h) dy -= h;
  out.shift_cells = {dx, dy};
  out.peak = max_v;
  // APCE over the whole map; PSR over the cells more than 2 from the peak (cyclic distance).
  double energy = 0.0;
  double side_sum = 0.0;
  double side_sq = 0.0;
  int side_n = 0;
  for (int y = 0; y < h; ++y) {
    const float* row = response.ptr<float>(y);
    const int ddy = std::min(std::abs(y - at.y), h - std::abs(y - at.y));
    for (int x = 0; x < w; ++x) {
      const double f = row[x];
      energy += (f - min_v) * (f - min_v);
      const int ddx = std::min(std::abs(x - at.x), w - std::abs(x - at.x));
      if (ddx > 2 || ddy > 2) {
        side_sum += f;
        side_sq += f * f;
        ++side_n;
      }
    }
  }
  energy /= static_cast<double>(w) * h;
  out.apce = energy > 1e-20 ? (max_v - min_v) * (max_v - min_v) / energy : 0.0;
  if (side_n > 1) {
    const double mean = side_sum / side_n;
    const double sd = std::sqrt(std::max(0.0, side_sq / side_n - mean * mean));
    out.psr = sd > 1e-12 ? (max_v - mean) / sd : 0.0;
  }
  return out;
}

}  // namespace skytrack::tracking::detail
