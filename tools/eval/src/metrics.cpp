#include "skytrack/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace skytrack::eval {

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  if (a.width <= 0.0 || a.height <= 0.0 || b.width <= 0.0 || b.height <= 0.0) return 0.0;
  const double ix = std::max(0.0, std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x));
  const double iy = std::max(0.0, std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y));
  const double inter = ix * iy;
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double centre_error_px(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double dx = (a.x + a.width / 2.0) - (b.x + b.width / 2.0);
  const double dy = (a.y + a.height / 2.0) - (b.y + b.height / 2.0);
  return std::hypot(dx, dy);
}

std::vector<double> precision_thresholds_px() {
  std::vector<double> t;
  for (int px = 0; px <= kPrecisionMaxPx; ++px) t.push_back(px);
  return t;
}

std::vector<double> success_thresholds() {
  std::vector<double> t;
  for (int i = 0; i <= kSuccessSteps; ++i) t.push_back(static_cast<double>(i) / kSuccessSteps);
  return t;
}

Score score(std::span<const FrameRecord> frames) {
  const auto p_thresholds = precision_thresholds_px();
  const auto s_thresholds = success_thresholds();
  Score s;
  s.precision_curve.assign(p_thresholds.size(), 0.0);
  s.success_curve.assign(s_thresholds.size(), 0.0);
  std::size_t within20 = 0;
  std::size_t lost = 0;
  bool started = false;    // from the first box on (frames before the start are neither)
  bool searching = false;  // a frame without a box since the last box on the target
  for (const auto& f : frames) {
    if (f.reported) started = true;
    if (started && !f.reported) searching = true;
    if (searching && f.reported && f.scored && centre_error_px(f.box, f.truth) <= kPrecisionFigurePx) {
      ++s.reacquisitions;
      searching = false;
    }
    if (!f.scored) continue;
    ++s.scored_frames;
    const double error = f.reported ? centre_error_px(f.box, f.truth) : std::numeric_limits<double>::infinity();
    const double overlap = f.reported ? iou(f.box, f.truth) : 0.0;
    if (!f.reported) ++lost;
    if (error <= kPrecisionFigurePx) ++within20;
    for (std::size_t i = 0; i < p_thresholds.size(); ++i) {
      if (error <= p_thresholds[i]) s.precision_curve[i] += 1.0;
    }
    for (std::size_t i = 0; i < s_thresholds.size(); ++i) {
      if (overlap > s_thresholds[i]) s.success_curve[i] += 1.0;
    }
  }
  if (s.scored_frames == 0) return s;
  const double n = static_cast<double>(s.scored_frames);
  for (auto& v : s.precision_curve) v /= n;
  for (auto& v : s.success_curve) v /= n;
  s.precision20 = static_cast<double>(within20) / n;
  s.lost_fraction = static_cast<double>(lost) / n;
  s.success_auc = std::accumulate(s.success_curve.begin(), s.success_curve.end(), 0.0) /
                  static_cast<double>(s.success_curve.size());
  return s;
}

Timing timing(std::span<const double> update_ms) {
  Timing t;
  if (update_ms.empty()) return t;
  std::vector<double> sorted{update_ms.begin(), update_ms.end()};
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  t.median_ms = n % 2 == 1 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0;
  t.mean_ms = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(n);
  return t;
}

}  // namespace skytrack::eval
