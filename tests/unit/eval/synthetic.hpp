#pragma once
// A small synthetic sequence on disk for the eval tests: a textured 40x40 target sliding over a
// textured background, 200x150 frames, OTB layout. Seeded, so every run writes the same pixels.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace skytrack::eval::testing {

inline cv::Rect2d synthetic_truth(int frame) {  // frame from 0
  return cv::Rect2d{30.0 + 2.0 * frame, 40.0 + 1.0 * frame, 40.0, 40.0};
}

inline std::filesystem::path write_synthetic_sequence(const std::filesystem::path& root, const std::string& name,
                                                      int frames, unsigned seed = 7) {
  const auto dir = root / name;
  std::filesystem::create_directories(dir / "img");
  cv::RNG rng{seed};
  cv::Mat background(150, 200, CV_8UC3);
  rng.fill(background, cv::RNG::UNIFORM, cv::Scalar::all(60), cv::Scalar::all(120));
  cv::GaussianBlur(background, background, {5, 5}, 1.5);
  cv::Mat target(40, 40, CV_8UC3);
  rng.fill(target, cv::RNG::UNIFORM, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(target, target, {3, 3}, 0.8);  // a little smoothing, as a real lens gives
  cv::rectangle(target, {6, 6, 28, 28}, cv::Scalar(250, 250, 250), 2);
  std::ofstream truth{dir / "groundtruth_rect.txt"};
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame = background.clone();
    const cv::Rect2d t = synthetic_truth(i);
    target.copyTo(frame(cv::Rect{static_cast<int>(t.x), static_cast<int>(t.y), 40, 40}));
    char file[32];
    std::snprintf(file, sizeof file, "%04d.png", i + 1);
    cv::imwrite((dir / "img" / file).string(), frame);
    truth << t.x << ',' << t.y << ',' << t.width << ',' << t.height << '\n';
  }
  return dir;
}

}  // namespace skytrack::eval::testing
