#include "synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

namespace skytrack::tracking::test {

namespace {
cv::Mat texture(cv::RNG& rng, cv::Size size, double blur_sigma, int lo, int hi) {
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(), blur_sigma);
  cv::normalize(noise, noise, lo, hi, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}
}  // namespace

SyntheticScene::SyntheticScene(std::uint32_t seed, cv::Size frame_size, int object_px) : object_px_(object_px) {
  cv::RNG rng(seed);
  ground_ = texture(rng, frame_size, 3.0, 60, 160);
  object_ = texture(rng, {object_px, object_px}, 2.0, 0, 255);
  cv::rectangle(object_, cv::Rect(0, 0, object_px, object_px), cv::Scalar(255), 2);  // a bright rim
}

cv::Rect SyntheticScene::box_at(cv::Point2d c) const {
  return {static_cast<int>(std::lround(c.x - 0.5 * object_px_)), static_cast<int>(std::lround(c.y - 0.5 * object_px_)),
          object_px_, object_px_};
}

cv::Mat SyntheticScene::render(const SceneObject& o, double gain, double offset, bool colour) const {
  cv::Mat frame = ground_.clone();
  if (!o.hidden) {
    // Object pixels land where M maps them: rotation about the object's centre, then translation.
    cv::Mat M = cv::getRotationMatrix2D(cv::Point2f(0.5f * (object_px_ - 1), 0.5f * (object_px_ - 1)), o.angle_deg, 1.0);
    M.at<double>(0, 2) += o.centre.x - 0.5 * object_px_;
    M.at<double>(1, 2) += o.centre.y - 0.5 * object_px_;
    cv::Mat warped;
    cv::Mat mask;
    cv::warpAffine(object_, warped, M, frame.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpAffine(cv::Mat(object_.size(), CV_8U, cv::Scalar(255)), mask, M, frame.size(), cv::INTER_NEAREST,
                   cv::BORDER_CONSTANT);
    warped.copyTo(frame, mask);
  } else {
    // Hidden under a bridge: a flat band three object sizes high across the whole frame.
    const int top = static_cast<int>(std::lround(o.centre.y)) - 3 * object_px_ / 2;
    cv::rectangle(frame, cv::Rect(0, top, frame.cols, 3 * object_px_), cv::Scalar(110), cv::FILLED);
  }
  frame.convertTo(frame, CV_8U, gain, offset);
  if (colour) cv::cvtColor(frame, frame, cv::COLOR_GRAY2BGR);
  return frame;
}

}  // namespace skytrack::tracking::test
