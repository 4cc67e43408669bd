#pragma once
// ZNCC matching pieces of the tracker: the kernel (eq. 1), peaks, rotated copies (eq. 2–3) and the
// model-coordinate sampling used by the warp-window search.
//
// Model coordinates: the template is a w_m×h_m image; the frame point p of a model point q (continuous
// coordinates, pixel i covers [i, i+1)) is   p = c + k·H(α)·(q − q_c),   H(α) = [cos α, sin α; −sin α, cos α]
// (eq. 3 with s = 1), c the target centre in the frame, q_c the centre of the model image, k frame pixels
// per model pixel. α > 0 turns the picture counter-clockwise on screen (y down), as cv::getRotationMatrix2D.
#include <opencv2/core.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace skytrack::tracking::detail {

// ZNCC (eq. 1) of `templ` at every position of `image` (both CV_8UC1) into `result` (CV_32FC1, size
// image − templ + 1). `result` may be a header on a larger preallocated buffer: it is then written in place.
void zncc_map(const cv::Mat& image, const cv::Mat& templ, cv::Mat& result);
// Block ZNCC: the template cut into n×n blocks, each block's ZNCC map (eq. 1 per block, each with its own
// mean and norm) at the block's offset, averaged. A shadow edge or glare across part of the target lowers
// only the blocks it crosses, where one whole-template ZNCC can fall to nothing.
//
// BlockZncc does it for several templates of one size over many windows of one size (the warp-window
// search: the running template and the anchor over each angle and scale; the whole-frame search: the 36
// rotated copies over one coarse frame), sharing the work through the DFT: each template block's spectrum
// is made once per template, each window's spectrum and integral images once per window, then one inverse
// DFT per block. cv::matchTemplate would redo all three for every block and every template.
// No allocation once the sizes have been seen. n = 1 is plain ZNCC (zncc_map) through the same path.
class BlockZncc {
 public:
  // Sizes of what follows and how many templates (slots); a change of any of them drops the spectra.
  void configure(cv::Size window, cv::Size templ, int n, int slots = 2);
  // Bytes the spectra of `slots` templates take for this window and template size (n blocks a side).
  [[nodiscard]] static std::size_t spectra_bytes(cv::Size window, int n, int slots);
  // Template `slot` (CV_8UC1, the configured size). `version` says when it changed: the spectra are
  // recomputed only when it differs from the last call's for that slot (or after configure()).
  void set_template(int slot, const cv::Mat& templ, std::uint64_t version);
  // The window (CV_8UC1, the configured size): its spectrum and integral images.
  void set_window(const cv::Mat& window);
  // The block ZNCC map of template `slot` over the window: (window − templ + 1), CV_32FC1; may be a
  // header on a larger buffer.
  void map(int slot, cv::Mat& result);

 private:
  struct Block {
    cv::Rect rect;      // in the template
    double norm = 0.0;  // sqrt(Σ (T − μ)²) over the block; 0 = flat block (scores 0)
  };
  cv::Size window_;
  cv::Size templ_;
  cv::Size dft_;
  int n_ = 0;
  std::vector<cv::Rect> rects_;
  struct Slot {
    std::vector<cv::Mat> spectra;  // per block: DFT of (T − μ) on the block, zero elsewhere (at the origin)
    std::vector<Block> blocks;
    std::uint64_t version = 0;
    bool valid = false;
  };
  std::vector<Slot> slots_;
  cv::Mat padded_;       // CV_32FC1, dft_
  cv::Mat window_spec_;  // DFT of the padded window
  cv::Mat product_;
  cv::Mat corr_;
  cv::Mat sum_;          // integral images of the window (CV_64F)
  cv::Mat sqsum_;
  std::vector<cv::Mat> inv_norm_;  // per block: 1 / the window's norm under it at each position (0: flat)
};

// The same for one template and one image (tests, callers without reuse).
void zncc_map_blocks(const cv::Mat& image, const cv::Mat& templ, int n, cv::Mat& result);
// ZNCC of two images of the same size (0 when either is flat).
[[nodiscard]] double zncc_same_size(const cv::Mat& a, const cv::Mat& b);
// Standard deviation of a CV_8UC1 image.
[[nodiscard]] double stddev(const cv::Mat& image);

struct Peak {
  cv::Point2d location;     // map coordinates (template top-left), sub-pixel when refined
  double score = -2.0;      // ZNCC at the peak, clamped to [-1, 1]; -2 when the map is empty
  double sharpness = 0.0;   // (peak − mean) / std of the map
};
// The best finite value of `map`; parabola fit through the 4 neighbours when `subpixel`.
[[nodiscard]] Peak find_peak(const cv::Mat& map, bool subpixel, bool with_sharpness);

// Inverse map (dst index → src index, for WARP_INVERSE_MAP) sampling a `size` image in model coordinates
// around frame centre `c` at angle α and k frame px per model px.
[[nodiscard]] cv::Matx23d model_to_frame(cv::Point2d c, double angle_deg, double k, cv::Size size);
// Sample the frame (CV_8UC1) into `out` (CV_8UC1, `size`; may be a header on a larger buffer), bilinear,
// replicated border.
void sample(const cv::Mat& grey, cv::Point2d c, double angle_deg, double k, cv::Size size, cv::Mat& out);
// Frame point of an offset d (model px) from the centre of a model image placed at c, α, k.
[[nodiscard]] cv::Point2d to_frame(cv::Point2d c, double angle_deg, double k, cv::Point2d d);

// The paper's bank: n copies of `templ` turned by i·360°/n about its centre (eq. 2–3, s = 1), same size;
// pixels that map from outside the patch are 0 (BORDER_CONSTANT), so the corners of every copy but the
// upright one are black.
[[nodiscard]] std::vector<cv::Mat> rotated_copies_zero_corners(const cv::Mat& templ, int n);
// Copies cut from the frame itself: copy i is what the target looks like turned by i·360°/n, sampled
// from the real pixels around it (a larger context), so no corner is empty.
[[nodiscard]] std::vector<cv::Mat> rotated_copies_context(const cv::Mat& grey, cv::Point2d c, double k,
                                                          cv::Size model_size, int n);

}  // namespace skytrack::tracking::detail
