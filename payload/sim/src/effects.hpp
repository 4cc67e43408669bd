#pragma once
// Sensor and environment effects applied to a rendered frame, each a pure function of
// (config, seed, frame index, time).
#include <cstdint>
#include <opencv2/core.hpp>
#include <skytrack/sim/config.hpp>

namespace skytrack::sim::detail {

struct Illumination {
  double gain = 1.0;
  double offset = 0.0;
};
[[nodiscard]] Illumination illumination_at(const IlluminationConfig& c, double time_s);

// The active vibration burst at time_s: its id (stable per burst, for the kernel angle), or -1.
[[nodiscard]] std::int64_t burst_at(const VibrationConfig& c, std::uint64_t seed, double time_s);

[[nodiscard]] bool dropped(double probability, std::uint64_t seed, std::uint64_t frame_index);

// In place on a CV_8UC3 image.
void apply_illumination(cv::Mat& image, Illumination il);
void apply_motion_blur(cv::Mat& image, int kernel_length_px, std::uint64_t seed, std::int64_t burst_id);
// Gaussian noise: a bank drawn once (seeded), larger than the frame by kNoisePad on each axis; each
// frame adds the window at a seeded per-frame offset (drawing fresh normals per frame cost ~2.5 ms).
inline constexpr int kNoisePad = 96;
[[nodiscard]] cv::Mat make_noise_bank(cv::Size frame, int channels, double sigma, std::uint64_t seed);
void apply_noise(cv::Mat& image, const cv::Mat& bank, std::uint64_t seed, std::uint64_t frame_index);

}  // namespace skytrack::sim::detail
