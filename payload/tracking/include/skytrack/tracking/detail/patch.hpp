#pragma once
// Cutting a resampled patch out of a frame: the region `region_px` (frame px, any size, may reach past
// the frame: replicated border) centred at `centre` (continuous coordinates: pixel i covers [i, i+1)),
// resampled to `out_size`. Enlarging or shrinking by up to 2x: bilinear at sub-pixel accuracy; shrinking
// more: area averaging over the whole pixels of the region (no aliasing; cost ∝ the region's area).
#include <opencv2/core.hpp>

namespace skytrack::tracking::detail {

// `scratch` keeps a buffer between calls. `out` may be a header on a larger buffer.
void crop_resized(const cv::Mat& image, cv::Point2d centre, cv::Size2d region_px, cv::Size out_size, cv::Mat& out,
                  cv::Mat& scratch);

}  // namespace skytrack::tracking::detail
