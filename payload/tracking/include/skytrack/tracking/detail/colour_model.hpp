#pragma once
// Staple's colour model (Bertinetto et al., "Staple: Complementary Learners for Real-Time Tracking", CVPR
// 2016, sec. 4): histograms of the object's colours (an inner box) and of the background around it (the
// patch minus the target box), each normalised by its pixel count and updated with a learning rate; a
// pixel's object likelihood is P(O | c) = ρ_O(c) / (ρ_O(c) + ρ_B(c)). Joint bins over B, G, R (bins³), or
// over grey when the frames carry no colour. A deformable target keeps its colours when its shape (what
// the HOG filter sees) changes.
#include <opencv2/core.hpp>

#include <vector>

namespace skytrack::tracking::detail {

class ColourModel {
 public:
  // bins per channel (a power of two, 2..256); channels 1 (grey) or 3 (BGR).
  void configure(int bins, int channels);
  [[nodiscard]] bool trained() const { return trained_; }
  // patch: CV_8UC(channels); target: the target box in it; inner: the object's box (inside target).
  void train(const cv::Mat& patch, const cv::Rect& target, const cv::Rect& inner, double rate);
  // P(O | colour) of every pixel of `patch` (CV_32F, patch size); 0 before the first train().
  void likelihood(const cv::Mat& patch, cv::Mat& out) const;

 private:
  [[nodiscard]] int bin(const std::uint8_t* px) const;
  void count(const cv::Mat& patch, const cv::Rect& area, const cv::Rect& hole, std::vector<float>& hist) const;

  int bins_ = 32;
  int channels_ = 3;
  int shift_ = 3;  // 8 − log2(bins)
  bool trained_ = false;
  std::vector<float> fg_;
  std::vector<float> bg_;
  std::vector<float> fg_new_;
  std::vector<float> bg_new_;
};

// The colour score of every cyclic shift of the cell grid (as CorrelationFilter::respond lays it out):
// the mean likelihood over a target-sized box centred at the patch centre plus the shift, the box's part
// outside the patch counting 0 (Staple's "centre likelihood", on cells). cell_means: the likelihood
// averaged per cell (grid size); target_cells: the target's size in cells.
void colour_response(const cv::Mat& cell_means, cv::Size2d target_cells, cv::Mat& integral, cv::Mat& out);

}  // namespace skytrack::tracking::detail
