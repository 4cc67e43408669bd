// DSST's 1-D scale filter (scale_filter.hpp).
#include <skytrack/tracking/detail/dcf.hpp>
#include <skytrack/tracking/detail/patch.hpp>
#include <skytrack/tracking/detail/scale_filter.hpp>

#include <algorithm>
#include <cmath>

namespace skytrack::tracking::detail {

void ScaleFilter::configure(const ScaleFilterConfig& config, cv::Size2d target_px) {
  config_ = config;
  config_.scales = std::max(1, config_.scales | 1);  // odd: one sample at the current scale
  target_px_ = target_px;
  const double area = target_px.width * target_px.height;
  const double f = area > config_.max_area_px ? std::sqrt(config_.max_area_px / area) : 1.0;
  const int min_side = 2 * config_.cell_px;  // FHOG needs 2 cells a side
  model_size_ = {std::max(min_side, static_cast<int>(std::floor(target_px.width * f))),
                 std::max(min_side, static_cast<int>(std::floor(target_px.height * f)))};
  const int s = config_.scales;
  const int c = (s - 1) / 2;
  window_ = hann(s);
  factors_.resize(static_cast<std::size_t>(s));
  for (int i = 0; i < s; ++i) factors_[static_cast<std::size_t>(i)] = static_cast<float>(std::pow(config_.step, i - c));
  // DSST's label: σ = sigma_factor · S / √33 (σ ≈ 1.44 samples for its 33 scales), peak at the middle sample.
  const double sigma = config_.sigma_factor * s / std::sqrt(33.0);
  cv::Mat label(1, s, CV_32F);
  for (int i = 0; i < s; ++i) label.at<float>(0, i) = static_cast<float>(std::exp(-0.5 * (i - c) * (i - c) / (sigma * sigma)));
  cv::dft(label, label_spec_, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  trained_ = false;
}

void ScaleFilter::samples(const cv::Mat& grey, cv::Point2d centre, double scale) {
  const int s = config_.scales;
  const double largest = factors_.back();
  // The largest sample's region once at model resolution (times its factor), then each sample from it.
  const cv::Size big(static_cast<int>(std::ceil(model_size_.width * largest)) + 2,
                     static_cast<int>(std::ceil(model_size_.height * largest)) + 2);
  const double frame_per_model_x = target_px_.width * scale / model_size_.width;
  const double frame_per_model_y = target_px_.height * scale / model_size_.height;
  crop_resized(grey, centre, {big.width * frame_per_model_x, big.height * frame_per_model_y}, big, largest_, scratch_);
  const cv::Point2d mid(0.5 * big.width, 0.5 * big.height);
  for (int i = 0; i < s; ++i) {
    const double k = factors_[static_cast<std::size_t>(i)];
    crop_resized(largest_, mid, {model_size_.width * k, model_size_.height * k}, model_size_, one_, scratch_);
    fhog_.compute(one_, config_.cell_px, features_);
    const int cells = features_.front().rows * features_.front().cols;
    const int d = cells * static_cast<int>(features_.size());
    if (samples_.rows != d || samples_.cols != s) samples_.create(d, s, CV_32F);
    const float w = window_[static_cast<std::size_t>(i)];
    int row = 0;
    for (const cv::Mat& channel : features_) {
      for (int y = 0; y < channel.rows; ++y) {
        const float* p = channel.ptr<float>(y);
        for (int x = 0; x < channel.cols; ++x) samples_.at<float>(row++, i) = w * p[x];
      }
    }
  }
  cv::dft(samples_, spec_, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
}

void ScaleFilter::train(const cv::Mat& grey, cv::Point2d centre, double scale, double rate) {
  samples(grey, centre, scale);
  const int s = config_.scales;
  const bool replace = !trained_ || rate >= 1.0 || num_.size() != spec_.size();
  const auto eta = static_cast<float>(replace ? 1.0 : rate);
  if (replace) {
    num_.create(spec_.size(), CV_32FC2);
    den_.create(1, s, CV_32F);
  }
  const auto* g = label_spec_.ptr<cv::Vec2f>(0);
  std::vector<float> den_new(static_cast<std::size_t>(s), 0.0F);
  for (int r = 0; r < spec_.rows; ++r) {
    const auto* x = spec_.ptr<cv::Vec2f>(r);
    auto* a = num_.ptr<cv::Vec2f>(r);
    for (int i = 0; i < s; ++i) {
      // conj(A) = G · conj(X)
      const cv::Vec2f v(g[i][0] * x[i][0] + g[i][1] * x[i][1], g[i][1] * x[i][0] - g[i][0] * x[i][1]);
      a[i] = replace ? v : (1.0F - eta) * a[i] + eta * v;
      den_new[static_cast<std::size_t>(i)] += x[i][0] * x[i][0] + x[i][1] * x[i][1];
    }
  }
  float* d = den_.ptr<float>(0);
  for (int i = 0; i < s; ++i) d[i] = replace ? den_new[static_cast<std::size_t>(i)] : (1.0F - eta) * d[i] + eta * den_new[static_cast<std::size_t>(i)];
  trained_ = true;
}

double ScaleFilter::estimate(const cv::Mat& grey, cv::Point2d centre, double scale) {
  if (!trained_) return 1.0;
  samples(grey, centre, scale);
  if (spec_.size() != num_.size()) return 1.0;
  const int s = config_.scales;
  cv::Mat acc(1, s, CV_32FC2, cv::Scalar::all(0.0));
  auto* sum = acc.ptr<cv::Vec2f>(0);
  for (int r = 0; r < spec_.rows; ++r) {
    const auto* z = spec_.ptr<cv::Vec2f>(r);
    const auto* a = num_.ptr<cv::Vec2f>(r);
    for (int i = 0; i < s; ++i)
      sum[i] += cv::Vec2f(z[i][0] * a[i][0] - z[i][1] * a[i][1], z[i][0] * a[i][1] + z[i][1] * a[i][0]);
  }
  const float* d = den_.ptr<float>(0);
  for (int i = 0; i < s; ++i) sum[i] *= 1.0F / (d[i] + static_cast<float>(config_.lambda));
  cv::Mat response;
  cv::dft(acc, response, cv::DFT_ROWS | cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  cv::Point at;
  double best = 0.0;
  cv::minMaxLoc(response, nullptr, &best, nullptr, &at);
  double offset = 0.0;
  if (at.x > 0 && at.x + 1 < s) {
    const double l = response.at<float>(0, at.x - 1);
    const double r = response.at<float>(0, at.x + 1);
    const double den = l - 2.0 * best + r;
    if (den < -1e-12) offset = std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
  }
  return std::pow(config_.step, at.x + offset - (s - 1) / 2);
}

}  // namespace skytrack::tracking::detail
