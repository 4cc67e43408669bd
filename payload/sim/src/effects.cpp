#include "effects.hpp"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "procedural.hpp"

namespace skytrack::sim::detail {
namespace {
// Streams of the per-frame mixer, so each effect draws its own numbers.
enum Stream : std::uint64_t { kDrop = 1, kNoise = 2, kBurstStart = 3, kBurstAngle = 4 };
}  // namespace

Illumination illumination_at(const IlluminationConfig& c, double time_s) {
  const double phase = 2.0 * std::numbers::pi * time_s / c.period_s;
  return {1.0 + c.gain_amplitude * std::sin(phase), c.offset_amplitude * std::sin(phase + 1.3)};
}

std::int64_t burst_at(const VibrationConfig& c, std::uint64_t seed, double time_s) {
  for (std::size_t i = 0; i < c.bursts.size(); ++i) {
    if (c.bursts[i].contains(time_s)) return static_cast<std::int64_t>(i);
  }
  if (c.random_bursts_per_min <= 0 || time_s < 0) return -1;
  // One burst per slot of 60 / rate seconds, at a seeded place inside its slot.
  const double slot_s = 60.0 / c.random_bursts_per_min;
  const auto k = static_cast<std::uint64_t>(time_s / slot_s);
  const double start = static_cast<double>(k) * slot_s +
                       unit(mix(seed, kBurstStart, k)) * std::max(0.0, slot_s - c.random_burst_duration_s);
  if (time_s >= start && time_s < start + c.random_burst_duration_s) {
    return static_cast<std::int64_t>(c.bursts.size() + k);
  }
  return -1;
}

bool dropped(double probability, std::uint64_t seed, std::uint64_t frame_index) {
  return probability > 0 && unit(mix(seed, kDrop, frame_index)) < probability;
}

void apply_illumination(cv::Mat& image, Illumination il) {
  if (il.gain == 1.0 && il.offset == 0.0) return;
  image.convertTo(image, -1, il.gain, il.offset);
}

void apply_motion_blur(cv::Mat& image, int kernel_length_px, std::uint64_t seed, std::int64_t burst_id) {
  if (kernel_length_px <= 1) return;
  const double angle = unit(mix(seed, kBurstAngle, static_cast<std::uint64_t>(burst_id))) * std::numbers::pi;
  const int n = kernel_length_px | 1;  // odd, so the kernel has a centre
  cv::Mat kernel = cv::Mat::zeros(n, n, CV_32F);
  const cv::Point2d c{n / 2.0 - 0.5, n / 2.0 - 0.5};
  const cv::Point2d d{std::cos(angle) * (n - 1) / 2.0, std::sin(angle) * (n - 1) / 2.0};
  cv::line(kernel, c - d, c + d, cv::Scalar{1.0}, 1, cv::LINE_AA);
  kernel /= cv::sum(kernel)[0];
  cv::filter2D(image, image, -1, kernel, cv::Point{-1, -1}, 0, cv::BORDER_REFLECT101);
}

cv::Mat make_noise_bank(cv::Size frame, int channels, double sigma, std::uint64_t seed) {
  if (sigma <= 0) return {};
  cv::RNG rng{mix(seed, kNoise, 0)};
  cv::Mat bank(frame.height + kNoisePad, frame.width + kNoisePad, CV_16SC(channels));
  rng.fill(bank, cv::RNG::NORMAL, 0.0, sigma);
  return bank;
}

void apply_noise(cv::Mat& image, const cv::Mat& bank, std::uint64_t seed, std::uint64_t frame_index) {
  if (bank.empty()) return;
  const std::uint64_t h = mix(seed, kNoise, frame_index + 1);
  const int dx = static_cast<int>(h % kNoisePad);
  const int dy = static_cast<int>((h >> 32U) % kNoisePad);
  cv::add(image, bank(cv::Rect{dx, dy, image.cols, image.rows}), image, cv::noArray(), image.type());
}

}  // namespace skytrack::sim::detail
