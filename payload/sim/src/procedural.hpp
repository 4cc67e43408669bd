#pragma once
// The embedded default world, drawn from a seed so the demo needs no files: a textured ground of
// fields, trees, buildings and roads (one road along the target's path), a car-like vehicle, a cloud.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace skytrack::sim::detail {

// A square BGR map of size_px, metres_per_pixel on the ground, its centre at the world origin.
// road_m is the target's path (world metres, closed), drawn as a road under it.
[[nodiscard]] cv::Mat procedural_ground(std::uint64_t seed, int size_px, double metres_per_pixel,
                                        const std::vector<cv::Point2d>& road_m);

// A BGRA car seen from above, front toward +x, length:width about 2.25:1, not symmetric front/back
// (bonnet, windscreen, a stripe on the front half, head and tail lights) so its rotation is visible.
[[nodiscard]] cv::Mat procedural_car(std::uint64_t seed);

// A BGRA cloud, feathered and textured; fully opaque within kCloudOpaqueFraction of its half side.
inline constexpr double kCloudOpaqueFraction = 0.5;
[[nodiscard]] cv::Mat procedural_cloud(std::uint64_t seed, int size_px);

// splitmix64: the one mixer behind every seeded choice, so streams never depend on call order.
[[nodiscard]] constexpr std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}
[[nodiscard]] constexpr std::uint64_t mix(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return mix(mix(seed ^ mix(a)) ^ mix(b + 0x632be59bd9b4e019ULL));
}
// Uniform in [0, 1) from a mixed value.
[[nodiscard]] constexpr double unit(std::uint64_t h) { return static_cast<double>(h >> 11U) * 0x1.0p-53; }

}  // namespace skytrack::sim::detail
