#pragma once
// A multi-channel discriminative correlation filter, learned in the Fourier domain: MOSSE (Bolme et al.,
// CVPR 2010) in the multi-channel form of DSST (Danelljan et al., BMVC 2014) and Staple (Bertinetto et al.,
// CVPR 2016), linear kernel:
//   train:    A_l ← (1 − η) A_l + η · conj(G) ⊙ X_l        B ← (1 − η) B + η · Σ_l conj(X_l) ⊙ X_l
//   respond:  r = F⁻¹( Σ_l conj(A_l) ⊙ Z_l / (B + λ) )
// X_l, Z_l: DFTs of the feature channels multiplied by a Hann (cosine) window; G: DFT of a Gaussian label
// of σ cells with its peak at shift (0, 0). r(dy, dx) scores the target moved by (dx, dy) cells; indices
// past half the grid are negative shifts (cyclic). Uses cv::dft / cv::mulSpectrums; no allocation once
// configured.
#include <skytrack/tracking/detail/fhog.hpp>

#include <opencv2/core.hpp>

#include <vector>

namespace skytrack::tracking::detail {

class CorrelationFilter {
 public:
  // grid: the feature maps' size (cells); sigma_cells: the label's σ; lambda: the regulariser λ.
  void configure(cv::Size grid, double sigma_cells, double lambda);
  [[nodiscard]] bool trained() const { return trained_; }
  [[nodiscard]] cv::Size grid() const { return grid_; }
  // x: channels of grid() (unwindowed); rate η in (0, 1]; the first call (or rate 1) replaces the model.
  void train(const FeatureMaps& x, double rate);
  // CV_32F response of grid() size (zeros before the first train()).
  void respond(const FeatureMaps& z, cv::Mat& response);

 private:
  void spectrum(const cv::Mat& channel, cv::Mat& out);  // DFT of channel ⊙ window

  cv::Size grid_;
  double lambda_ = 1e-3;
  bool trained_ = false;
  cv::Mat window_;           // Hann, CV_32F
  // Spectra in OpenCV's packed CCS layout (CV_32F, grid size).
  cv::Mat label_spec_;       // G
  std::vector<cv::Mat> num_; // conj(A_l)
  cv::Mat den_;              // B, each value in both slots of its (Re, Im) pair
  cv::Mat den_lambda_;       // B + λ
  cv::Mat windowed_;         // scratch
  cv::Mat spec_;             // scratch spectrum
  cv::Mat acc_;              // Σ_l conj(A_l) ⊙ Z_l
  cv::Mat product_;
  cv::Mat den_new_;
};

// 1-D Hann window of n samples (n ≥ 1), as Matlab's hann(n): 0.5 (1 − cos(2π (i + 1) / (n + 1))).
[[nodiscard]] std::vector<float> hann(int n);

// What a response map says: the peak (sub-cell, as a cyclic shift in cells) and how sure it is.
struct ResponsePeak {
  cv::Point2d shift_cells;  // (dx, dy), wrapped to (−grid/2, grid/2]
  double peak = 0.0;        // Fmax
  double apce = 0.0;        // average peak-to-correlation energy (Wang et al., LMCF, CVPR 2017):
                            // |Fmax − Fmin|² / mean((F − Fmin)²)
  double psr = 0.0;         // peak-to-sidelobe ratio (Bolme et al.): (Fmax − μ_s) / σ_s outside ±2 cells
};
// Parabola through the peak and its cyclic neighbours for the sub-cell shift.
[[nodiscard]] ResponsePeak analyse_response(const cv::Mat& response);

}  // namespace skytrack::tracking::detail
