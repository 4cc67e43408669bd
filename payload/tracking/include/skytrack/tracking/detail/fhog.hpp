#pragma once
// Felzenszwalb's HOG ("FHOG": Felzenszwalb, Girshick, McAllester, Ramanan, "Object Detection with
// Discriminatively Trained Part-Based Models", TPAMI 2010, sec. 6), the feature the correlation-filter
// trackers (KCF, DSST, Staple, CSRT) use, written from that description:
//   - centred-difference gradients; each pixel votes its magnitude into the nearest of 18 contrast-
//     sensitive orientations (20° apart over 360°), bilinearly into the 4 nearest cells (cell_px square);
//   - 4 normalisations per cell: the gradient energy of the contrast-insensitive (9-bin) histograms over
//     each of the 4 blocks of 2x2 cells that contain the cell; every vote divided by each, truncated at 0.2;
//   - the 108 values projected to 31 (the paper's analytic projection): 18 contrast-sensitive and 9
//     insensitive orientation sums over the 4 normalisations (× 0.5), and 4 texture sums over the 18
//     orientations per normalisation (× 0.2357 = 1/√18).
// Cells at the patch border use the nearest block inside (no cells are dropped): out has one cell per
// cell_px × cell_px of the input.
#include <opencv2/core.hpp>

#include <vector>

namespace skytrack::tracking::detail {

inline constexpr int kFhogChannels = 31;

// Feature maps: one CV_32FC1 matrix per channel, all the same size (cells).
using FeatureMaps = std::vector<cv::Mat>;

// Reusable buffers: no allocation once a patch size has been seen.
class Fhog {
 public:
  // grey: CV_8UC1, at least 2 cells a side (else, or another type: all zeros); out gets kFhogChannels maps
  // of (grey.cols / cell_px) × (grey.rows / cell_px) cells (pixels past the last whole cell are ignored).
  void compute(const cv::Mat& grey, int cell_px, FeatureMaps& out);

 private:
  void vote(const cv::Mat& grey, int cell_px, int cells_x, int cells_y);  // → hist_: the bilinear votes
  void normalise(int cells_x, int cells_y, FeatureMaps& out);             // hist_ → the 31 channels

  cv::Mat hist_;    // (cells_y + 2) × (cells_x + 2) · 18 orientations, CV_32F: a cell of margin around
  cv::Mat row_;     // one pixel row's votes, laid out as a row of hist_
  cv::Mat energy_;  // cells, contrast-insensitive energy
  std::vector<int> cell_of_x_;
  std::vector<float> weight_of_x_;
};

}  // namespace skytrack::tracking::detail
