#pragma once
// Seeded synthetic footage for the tracker tests: a textured object moving over textured ground, turning,
// changing brightness, optionally hidden behind an occluder.
#include <opencv2/core.hpp>

#include <cstdint>

namespace skytrack::tracking::test {

struct SceneObject {
  cv::Point2d centre;      // frame px
  double angle_deg = 0.0;  // counter-clockwise on screen
  bool hidden = false;     // covered by an occluder this frame
};

class SyntheticScene {
 public:
  SyntheticScene(std::uint32_t seed, cv::Size frame_size, int object_px);
  // The frame with the object drawn at `o`, brightness gain·I + offset, grey CV_8UC1 (or BGR when colour).
  [[nodiscard]] cv::Mat render(const SceneObject& o, double gain = 1.0, double offset = 0.0, bool colour = false) const;
  [[nodiscard]] cv::Rect box_at(cv::Point2d centre) const;  // the axis-aligned box of the upright object
  [[nodiscard]] const cv::Mat& object() const { return object_; }

 private:
  cv::Mat ground_;
  cv::Mat object_;
  int object_px_;
};

}  // namespace skytrack::tracking::test
