#pragma once
// What is drawn over a received frame: the tracker's box, its search window and the image centre,
// all in that frame's pixels (the payload reports them in the frame it tracked on).
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace skytrack::gcs {

struct PixelRect {
  int x = 0, y = 0, w = 0, h = 0;
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

struct FrameOverlay {
  std::optional<PixelRect> track_box;      // red
  std::optional<PixelRect> search_window;  // green (paper, Fig. 5)
  std::optional<PixelRect> selection;      // purple: the operator's box being placed
  double rotation_deg = 0.0;               // drawn as a tick from the box centre
  std::string caption;                     // e.g. "TRACKING 0.94 #1234"
};

// Draws on a BGR image in place. Rectangles outside the image are clipped, never fail.
void draw_overlay(cv::Mat& bgr, const FrameOverlay& overlay);

}  // namespace skytrack::gcs
