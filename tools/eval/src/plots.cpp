#include "skytrack/eval/plots.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "skytrack/eval/metrics.hpp"

namespace skytrack::eval {
namespace {

constexpr int kWidth = 800;
constexpr int kHeight = 600;
constexpr int kLeft = 80, kRight = 30, kTop = 50, kBottom = 70;  // plot-area margins, px
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// Distinct colours (BGR), the first ones close to the OTB toolkit's.
cv::Scalar colour(int index) {
  static constexpr int kPalette[][3] = {{0, 0, 255},   {255, 0, 0},   {0, 160, 0},   {0, 0, 0},
                                        {255, 0, 255}, {0, 200, 255}, {128, 128, 0}, {0, 100, 200},
                                        {200, 100, 0}, {128, 0, 128}, {90, 90, 90},  {0, 128, 128}};
  const auto& c = kPalette[static_cast<std::size_t>(index) % std::size(kPalette)];
  return cv::Scalar(c[0], c[1], c[2]);
}

// Solid for the first palette round, dashed for the next, so more trackers than colours stay apart.
void polyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& c, int index) {
  const bool dashed = (static_cast<std::size_t>(index) / 12) % 2 == 1;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (dashed && i % 2 == 0) continue;
    cv::line(img, pts[i - 1], pts[i], c, 2, cv::LINE_AA);
  }
}

void centred_text(cv::Mat& img, const std::string& s, cv::Point centre, double size, int thickness = 1) {
  int base = 0;
  const cv::Size t = cv::getTextSize(s, kFont, size, thickness, &base);
  cv::putText(img, s, {centre.x - t.width / 2, centre.y + t.height / 2}, kFont, size, {0, 0, 0}, thickness,
              cv::LINE_AA);
}

}  // namespace

expected<cv::Mat, std::string> draw_curves(const PlotText& text, const std::vector<double>& x,
                                           std::vector<Curve> curves) {
  if (x.size() < 2 || !std::is_sorted(x.begin(), x.end()) || x.front() == x.back()) {
    return skytrack::unexpected(std::string{"plot '"} + text.title + "': need at least two increasing x values");
  }
  for (const auto& c : curves) {
    if (c.y.size() != x.size()) {
      return skytrack::unexpected(fmt::format("plot '{}': curve '{}' has {} points for {} x values", text.title,
                                              c.label, c.y.size(), x.size()));
    }
  }
  cv::Mat img(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect area{kLeft, kTop, kWidth - kLeft - kRight, kHeight - kTop - kBottom};
  const auto px = [&](double xv, double yv) {
    const double fx = (xv - x.front()) / (x.back() - x.front());
    const double fy = std::clamp(yv, 0.0, 1.0);
    return cv::Point{area.x + static_cast<int>(std::lround(fx * area.width)),
                     area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  };
  // Grid and ticks: 10 divisions on each axis.
  for (int i = 0; i <= 10; ++i) {
    const double xv = x.front() + (x.back() - x.front()) * i / 10.0;
    const double yv = i / 10.0;
    cv::line(img, px(xv, 0.0), px(xv, 1.0), {225, 225, 225}, 1);
    cv::line(img, px(x.front(), yv), px(x.back(), yv), {225, 225, 225}, 1);
    const double step = (x.back() - x.front()) / 10.0;
    const std::string xs = step >= 1.0 ? fmt::format("{:.0f}", xv) : fmt::format("{:.1f}", xv);
    centred_text(img, xs, px(xv, 0.0) + cv::Point{0, 16}, 0.45);
    centred_text(img, fmt::format("{:.1f}", yv), px(x.front(), yv) - cv::Point{26, 0}, 0.45);
  }
  cv::rectangle(img, area, {0, 0, 0}, 1);
  centred_text(img, text.title, {kWidth / 2, kTop / 2}, 0.65, 2);
  centred_text(img, text.x_label, {area.x + area.width / 2, kHeight - kBottom / 2 + 8}, 0.55);
  // The y label, written horizontally then rotated into the left margin.
  {
    int base = 0;
    const cv::Size t = cv::getTextSize(text.y_label, kFont, 0.55, 1, &base);
    cv::Mat label(t.height + base + 4, t.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, text.y_label, {2, t.height + 2}, kFont, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
    cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
    const cv::Rect at{8, area.y + area.height / 2 - label.rows / 2, label.cols, label.rows};
    if ((at & cv::Rect{0, 0, img.cols, img.rows}) == at) label.copyTo(img(at));
  }
  for (const auto& c : curves) {
    std::vector<cv::Point> pts;
    for (std::size_t i = 0; i < x.size(); ++i) pts.push_back(px(x[i], c.y[i]));
    polyline(img, pts, colour(c.colour_index), c.colour_index);
  }
  // Legend, best first, in the lower left corner of the plot area (where OTB's curves leave room).
  std::stable_sort(curves.begin(), curves.end(), [](const Curve& a, const Curve& b) { return a.figure > b.figure; });
  const int row = 20;
  int width = 0;
  for (const auto& c : curves) {
    int base = 0;
    width = std::max(width, cv::getTextSize(fmt::format("[{:.3f}] {}", c.figure, c.label), kFont, 0.45, 1, &base).width);
  }
  const int height = row * static_cast<int>(curves.size()) + 8;
  const cv::Rect box{area.x + 10, area.y + area.height - height - 10, width + 50, height};
  if (!curves.empty()) {
    cv::rectangle(img, box, {255, 255, 255}, cv::FILLED);
    cv::rectangle(img, box, {0, 0, 0}, 1);
  }
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const int y = box.y + 16 + row * static_cast<int>(i);
    const auto& c = curves[i];
    polyline(img, {{box.x + 6, y - 4}, {box.x + 22, y - 4}, {box.x + 38, y - 4}}, colour(c.colour_index),
             c.colour_index);
    cv::putText(img, fmt::format("[{:.3f}] {}", c.figure, c.label), {box.x + 44, y}, kFont, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  return img;
}

cv::Mat draw_snapshot(const Snapshot& snapshot, const std::vector<std::string>& trackers,
                      const std::string& sequence) {
  const double zoom = snapshot.image.cols < 640 ? std::ceil(640.0 / snapshot.image.cols) : 1.0;
  cv::Mat img;
  cv::resize(snapshot.image, img, cv::Size{}, zoom, zoom, cv::INTER_LINEAR);
  const int thick = img.cols >= 1000 ? 3 : 2;
  const auto rect = [&](const cv::Rect2d& r) {
    return cv::Rect{static_cast<int>(std::lround(r.x * zoom)), static_cast<int>(std::lround(r.y * zoom)),
                    static_cast<int>(std::lround(r.width * zoom)), static_cast<int>(std::lround(r.height * zoom))};
  };
  for (std::size_t k = 0; k < snapshot.boxes.size(); ++k) {
    if (snapshot.boxes[k]) cv::rectangle(img, rect(*snapshot.boxes[k]), colour(static_cast<int>(k)), thick);
  }
  if (snapshot.truth) {  // drawn last and thin, so it stays visible under boxes that agree with it
    cv::rectangle(img, rect(*snapshot.truth), {0, 0, 0}, 3);
    cv::rectangle(img, rect(*snapshot.truth), {255, 255, 255}, 1);
  }
  const auto label = [&](const std::string& s, cv::Point at, const cv::Scalar& c) {
    cv::putText(img, s, at, kFont, 0.6, {0, 0, 0}, 4, cv::LINE_AA);
    cv::putText(img, s, at, kFont, 0.6, c, 2, cv::LINE_AA);
  };
  label(fmt::format("{} #{:04d}", sequence, snapshot.frame_index + 1), {10, 26}, {255, 255, 255});
  label(snapshot.truth ? "ground truth" : "ground truth: not scored", {10, 52}, {255, 255, 255});
  for (std::size_t k = 0; k < trackers.size() && k < snapshot.boxes.size(); ++k) {
    const std::string s = trackers[k] + (snapshot.boxes[k] ? "" : " (nothing)");
    label(s, {10, 78 + 26 * static_cast<int>(k)}, colour(static_cast<int>(k)));
  }
  return img;
}

expected<void, std::string> write_plots(const std::filesystem::path& dir, const std::vector<SequenceRun>& runs) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "frames", ec);
  if (ec) return skytrack::unexpected(dir.string() + ": " + ec.message());
  const auto save = [](const std::filesystem::path& file, const cv::Mat& img) -> expected<void, std::string> {
    try {
      if (!cv::imwrite(file.string(), img)) return skytrack::unexpected(file.string() + ": cannot be written");
    } catch (const cv::Exception& e) {
      return skytrack::unexpected(file.string() + ": " + e.what());
    }
    return {};
  };
  const auto p_x = precision_thresholds_px();
  const auto s_x = success_thresholds();
  std::vector<std::string> order;
  std::map<std::string, std::pair<std::vector<Curve>, std::vector<Curve>>> all;  // tracker → per-sequence curves

  const auto plot_pair = [&](const std::string& name, const std::vector<Curve>& precision,
                             const std::vector<Curve>& success) -> expected<void, std::string> {
    auto p = draw_curves({"Precision plots of OPE - " + name, "Location error threshold (px, original resolution)",
                          "Precision"},
                         p_x, precision);
    if (!p) return skytrack::unexpected(p.error());
    if (auto ok = save(dir / ("precision_" + name + ".png"), *p); !ok) return ok;
    auto s = draw_curves({"Success plots of OPE - " + name, "Overlap threshold", "Success rate"}, s_x, success);
    if (!s) return skytrack::unexpected(s.error());
    return save(dir / ("success_" + name + ".png"), *s);
  };

  for (const auto& sequence : runs) {
    std::vector<Curve> precision;
    std::vector<Curve> success;
    std::vector<std::string> names;
    for (const auto& run : sequence.runs) {
      if (std::find(order.begin(), order.end(), run.tracker) == order.end()) order.push_back(run.tracker);
      const int index = static_cast<int>(std::find(order.begin(), order.end(), run.tracker) - order.begin());
      const Score s = score(run.frames);
      precision.push_back(Curve{run.tracker, s.precision_curve, s.precision20, index});
      success.push_back(Curve{run.tracker, s.success_curve, s.success_auc, index});
      all[run.tracker].first.push_back(precision.back());
      all[run.tracker].second.push_back(success.back());
      names.push_back(run.tracker);
    }
    if (auto ok = plot_pair(sequence.sequence, precision, success); !ok) return ok;
    for (const auto& snap : sequence.snapshots) {
      const auto file = dir / "frames" / fmt::format("{}_{:04d}.png", sequence.sequence, snap.frame_index + 1);
      if (auto ok = save(file, draw_snapshot(snap, names, sequence.sequence)); !ok) return ok;
    }
  }
  if (runs.empty()) return {};
  std::vector<Curve> precision;
  std::vector<Curve> success;
  const auto average = [](const std::vector<Curve>& per_sequence) {
    Curve mean = per_sequence.front();
    for (std::size_t i = 1; i < per_sequence.size(); ++i) {
      for (std::size_t j = 0; j < mean.y.size(); ++j) mean.y[j] += per_sequence[i].y[j];
      mean.figure += per_sequence[i].figure;
    }
    const double n = static_cast<double>(per_sequence.size());
    for (auto& v : mean.y) v /= n;
    mean.figure /= n;
    return mean;
  };
  for (const auto& tracker : order) {
    precision.push_back(average(all[tracker].first));
    success.push_back(average(all[tracker].second));
  }
  return plot_pair("all", precision, success);
}

}  // namespace skytrack::eval
