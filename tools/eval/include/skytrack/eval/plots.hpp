#pragma once
// Pictures of an evaluation, drawn with OpenCV, the way the OTB toolkit shows them: precision plot
// (share of frames within a centre-error threshold, 0..50 px; legend "[P20] name") and success plot
// (share of frames above an IoU threshold, 0..1; legend "[AUC] name"), one curve per tracker, legend
// sorted best first; plus annotated frames with the ground truth and every tracker's box.
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "skytrack/eval/runner.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

struct Curve {
  std::string label;
  std::vector<double> y;  // one per x value, in 0..1
  double figure = 0.0;    // what the legend shows (P20 or AUC)
  int colour_index = 0;   // keeps a tracker's colour the same in every picture
};

struct PlotText {
  std::string title;
  std::string x_label;
  std::string y_label;
};

// An 800x600 BGR picture. x must be increasing; curves with another length than x are refused.
[[nodiscard]] expected<cv::Mat, std::string> draw_curves(const PlotText& text, const std::vector<double>& x,
                                                         std::vector<Curve> curves);

// The frame with the ground truth (white) and each tracker's box (its colour), a legend and the frame
// number; frames narrower than 640 px are enlarged so the text stays legible.
[[nodiscard]] cv::Mat draw_snapshot(const Snapshot& snapshot, const std::vector<std::string>& trackers,
                                    const std::string& sequence);

// dir/precision_<sequence>.png, dir/success_<sequence>.png for each sequence and for "all" (the curves
// averaged over sequences, as OTB's overall plots), dir/frames/<sequence>_<frame>.png.
[[nodiscard]] expected<void, std::string> write_plots(const std::filesystem::path& dir,
                                                      const std::vector<SequenceRun>& runs);

}  // namespace skytrack::eval
