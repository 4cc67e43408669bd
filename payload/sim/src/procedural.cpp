#include "procedural.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace skytrack::sim::detail {
namespace {

// Smooth multiplicative variation: a coarse random grid resized up (value noise).
cv::Mat value_noise(cv::RNG& rng, cv::Size size, int cells, double amplitude) {
  cv::Mat coarse(cells, cells, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, 1.0 - amplitude, 1.0 + amplitude);
  cv::Mat fine;
  cv::resize(coarse, fine, size, 0, 0, cv::INTER_CUBIC);
  return fine;
}

struct Field {
  cv::Rect rect;
};

// Splits the map into irregular rectangles, like a patchwork of fields.
void split(cv::RNG& rng, cv::Rect r, int min_side, std::vector<Field>& out) {
  const bool can_x = r.width > 2 * min_side;
  const bool can_y = r.height > 2 * min_side;
  if ((!can_x && !can_y) || (out.size() > 6 && rng.uniform(0.0, 1.0) < 0.12)) {
    out.push_back({r});
    return;
  }
  const bool along_x = can_x && (!can_y || r.width >= r.height);
  if (along_x) {
    const int cut = rng.uniform(min_side, r.width - min_side);
    split(rng, {r.x, r.y, cut, r.height}, min_side, out);
    split(rng, {r.x + cut, r.y, r.width - cut, r.height}, min_side, out);
  } else {
    const int cut = rng.uniform(min_side, r.height - min_side);
    split(rng, {r.x, r.y, r.width, cut}, min_side, out);
    split(rng, {r.x, r.y + cut, r.width, r.height - cut}, min_side, out);
  }
}

void draw_fields(cv::RNG& rng, cv::Mat& map, double px_per_m) {
  std::vector<Field> fields;
  split(rng, {0, 0, map.cols, map.rows}, std::max(32, static_cast<int>(25 * px_per_m)), fields);
  static const cv::Scalar palette[] = {{60, 120, 70}, {50, 140, 95},  {70, 150, 150}, {60, 110, 120},
                                       {40, 100, 60}, {90, 160, 170}, {55, 125, 85},  {80, 130, 140}};
  for (const auto& f : fields) {
    const cv::Scalar base = palette[rng.uniform(0, 8)];
    map(f.rect).setTo(base);
    // Ploughed or mown stripes at a random angle.
    const double angle = rng.uniform(0.0, CV_PI);
    const int spacing = rng.uniform(4, 14);
    const cv::Scalar stripe = base * rng.uniform(0.75, 0.92);
    const cv::Point2d d{std::cos(angle), std::sin(angle)};
    const cv::Point2d n{-d.y, d.x};
    const double reach = std::hypot(f.rect.width, f.rect.height);
    const cv::Point2d c{f.rect.x + f.rect.width / 2.0, f.rect.y + f.rect.height / 2.0};
    cv::Mat roi = map(f.rect);
    for (double o = -reach / 2; o < reach / 2; o += spacing) {
      const cv::Point2d p = c + n * o - cv::Point2d(f.rect.tl());
      cv::line(roi, p - d * reach, p + d * reach, stripe, std::max(1, spacing / 3), cv::LINE_AA);
    }
    // A dark hedge at the field's border.
    cv::rectangle(map, f.rect, cv::Scalar{30, 70, 40}, std::max(1, static_cast<int>(0.8 * px_per_m)));
  }
}

void draw_trees(cv::RNG& rng, cv::Mat& map, double px_per_m) {
  const int count = map.rows * map.cols / 6000;
  for (int i = 0; i < count; ++i) {
    const cv::Point c{rng.uniform(0, map.cols), rng.uniform(0, map.rows)};
    const int r = std::max(2, static_cast<int>(rng.uniform(1.5, 4.0) * px_per_m));
    cv::circle(map, c + cv::Point{r / 3, r / 3}, r, cv::Scalar{25, 45, 30}, -1, cv::LINE_AA);  // shadow
    cv::circle(map, c, r, cv::Scalar{30.0, static_cast<double>(rng.uniform(80, 120)), 40.0}, -1, cv::LINE_AA);
  }
}

void draw_buildings(cv::RNG& rng, cv::Mat& map, double px_per_m) {
  const int count = map.rows * map.cols / 40000;
  static const cv::Scalar roofs[] = {{60, 70, 170}, {120, 120, 125}, {80, 100, 140}, {170, 170, 175}};
  for (int i = 0; i < count; ++i) {
    const cv::Size s{static_cast<int>(rng.uniform(6.0, 20.0) * px_per_m),
                     static_cast<int>(rng.uniform(6.0, 16.0) * px_per_m)};
    const cv::Point2f c(static_cast<float>(rng.uniform(0, map.cols)),
                        static_cast<float>(rng.uniform(0, map.rows)));
    const float angle = static_cast<float>(rng.uniform(0.0, 90.0));
    cv::Point2f corners[4];
    cv::RotatedRect{c + cv::Point2f{3, 3}, cv::Size2f(s), angle}.points(corners);
    std::vector<cv::Point> poly(corners, corners + 4);
    cv::fillConvexPoly(map, poly, cv::Scalar{35, 45, 40}, cv::LINE_AA);  // shadow
    cv::RotatedRect{c, cv::Size2f(s), angle}.points(corners);
    poly.assign(corners, corners + 4);
    const cv::Scalar roof = roofs[rng.uniform(0, 4)];
    cv::fillConvexPoly(map, poly, roof, cv::LINE_AA);
    cv::line(map, (poly[0] + poly[1]) / 2, (poly[2] + poly[3]) / 2, roof * 0.8, 1, cv::LINE_AA);  // ridge
  }
}

void draw_road(cv::Mat& map, const std::vector<cv::Point>& pts, double px_per_m, bool closed) {
  const int width = std::max(3, static_cast<int>(8.0 * px_per_m));
  cv::polylines(map, pts, closed, cv::Scalar{95, 100, 100}, width + 4, cv::LINE_AA);  // verge
  cv::polylines(map, pts, closed, cv::Scalar{72, 74, 76}, width, cv::LINE_AA);        // asphalt
  // Edge lines on both sides.
  cv::Mat edge = cv::Mat::zeros(map.size(), CV_8U);
  cv::polylines(edge, pts, closed, 255, width - 2, cv::LINE_8);
  cv::Mat inner;
  cv::erode(edge, inner, cv::Mat(), cv::Point(-1, -1), std::max(1, static_cast<int>(0.3 * px_per_m)));
  cv::Mat lines = edge - inner;
  map.setTo(cv::Scalar{200, 205, 205}, lines);
}

}  // namespace

cv::Mat procedural_ground(std::uint64_t seed, int size_px, double metres_per_pixel,
                          const std::vector<cv::Point2d>& road_m) {
  cv::RNG rng{mix(seed, 0x67726f756e64ULL, 0)};
  const double px_per_m = 1.0 / metres_per_pixel;
  cv::Mat map(size_px, size_px, CV_8UC3);
  draw_fields(rng, map, px_per_m);
  draw_trees(rng, map, px_per_m);
  draw_buildings(rng, map, px_per_m);
  // A few straight roads across the map, then the one the target drives on.
  for (int i = 0; i < 3; ++i) {
    const bool vertical = i % 2 == 0;
    const int at = rng.uniform(size_px / 8, size_px * 7 / 8);
    std::vector<cv::Point> pts =
        vertical ? std::vector<cv::Point>{{at, -10}, {at + rng.uniform(-200, 200), size_px + 10}}
                 : std::vector<cv::Point>{{-10, at}, {size_px + 10, at + rng.uniform(-200, 200)}};
    draw_road(map, pts, px_per_m, false);
  }
  std::vector<cv::Point> road;
  for (std::size_t i = 0; i < road_m.size(); i += 8) {
    road.emplace_back(cvRound(road_m[i].x * px_per_m + size_px / 2.0),
                      cvRound(road_m[i].y * px_per_m + size_px / 2.0));
  }
  draw_road(map, road, px_per_m, true);
  // Light and fine texture: smooth brightness variation, then grain, then a little blur.
  cv::Mat shade = value_noise(rng, map.size(), 24, 0.12);
  cv::Mat f;
  map.convertTo(f, CV_32FC3);
  cv::Mat shade3;
  cv::merge(std::vector<cv::Mat>{shade, shade, shade}, shade3);
  f = f.mul(shade3);
  cv::Mat grain(map.size(), CV_32FC3);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, 7.0);
  f += grain;
  f.convertTo(map, CV_8UC3);
  cv::GaussianBlur(map, map, cv::Size{3, 3}, 0.7);
  return map;
}

cv::Mat procedural_car(std::uint64_t seed) {
  constexpr int kLength = 90;  // px, front at +x
  constexpr int kWidth = 40;
  cv::RNG rng{mix(seed, 0x636172ULL, 0)};
  cv::Mat bgr(kWidth, kLength, CV_8UC3, cv::Scalar{0, 0, 0});
  cv::Mat alpha = cv::Mat::zeros(kWidth, kLength, CV_8U);
  const cv::Scalar body{45, 50, 190};  // red
  const cv::Rect outline{2, 2, kLength - 4, kWidth - 4};
  // Rounded body: a rectangle with circles at the corners (the front rounder than the back).
  auto body_shape = [&](cv::Mat& m, const cv::Scalar& v) {
    cv::rectangle(m, {outline.x + 8, outline.y, outline.width - 20, outline.height}, v, -1, cv::LINE_AA);
    cv::rectangle(m, {outline.x, outline.y + 5, outline.width, outline.height - 10}, v, -1, cv::LINE_AA);
    cv::circle(m, {outline.x + 6, outline.y + 5}, 5, v, -1, cv::LINE_AA);
    cv::circle(m, {outline.x + 6, outline.br().y - 6}, 5, v, -1, cv::LINE_AA);
    cv::circle(m, {outline.br().x - 12, outline.y + 11}, 11, v, -1, cv::LINE_AA);
    cv::circle(m, {outline.br().x - 12, outline.br().y - 12}, 11, v, -1, cv::LINE_AA);
  };
  body_shape(bgr, body);
  body_shape(alpha, cv::Scalar{255});
  // Windscreen (front, large) and rear window (small), both dark glass; the roof between them.
  const std::vector<cv::Point> screen{{54, 6}, {62, 9}, {62, 30}, {54, 33}};
  cv::fillConvexPoly(bgr, screen, cv::Scalar{70, 50, 40}, cv::LINE_AA);
  cv::rectangle(bgr, cv::Rect{18, 9, 6, 22}, cv::Scalar{70, 50, 40}, -1, cv::LINE_AA);
  cv::rectangle(bgr, cv::Rect{25, 8, 28, 24}, body * 1.15, -1, cv::LINE_AA);
  // A white stripe on the bonnet only, off-centre: breaks the left/right symmetry too.
  cv::rectangle(bgr, cv::Rect{63, 13, 24, 6}, cv::Scalar{235, 235, 235}, -1, cv::LINE_AA);
  // Headlights (front corners) and tail lights (rear corners).
  cv::rectangle(bgr, cv::Rect{84, 6, 3, 6}, cv::Scalar{190, 250, 255}, -1);
  cv::rectangle(bgr, cv::Rect{84, 28, 3, 6}, cv::Scalar{190, 250, 255}, -1);
  cv::rectangle(bgr, cv::Rect{2, 6, 3, 6}, cv::Scalar{20, 20, 120}, -1);
  cv::rectangle(bgr, cv::Rect{2, 28, 3, 6}, cv::Scalar{20, 20, 120}, -1);
  // Paint grain.
  cv::Mat grain(bgr.size(), CV_16SC3);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, 6.0);
  cv::add(bgr, grain, bgr, cv::noArray(), CV_8UC3);
  cv::Mat bgra;
  cv::merge(std::vector<cv::Mat>{bgr, alpha}, bgra);
  return bgra;
}

cv::Mat procedural_cloud(std::uint64_t seed, int size_px) {
  cv::RNG rng{mix(seed, 0x636c6f7564ULL, 0)};
  const cv::Size size{size_px, size_px};
  cv::Mat shade = value_noise(rng, size, 8, 0.15);
  cv::Mat edge = value_noise(rng, size, 10, 0.12);
  cv::Mat bgr(size, CV_8UC3);
  cv::Mat alpha(size, CV_8U);
  const double r0 = size_px / 2.0;
  for (int y = 0; y < size_px; ++y) {
    for (int x = 0; x < size_px; ++x) {
      // r reaches 1 before the square's edge (0.85 of the half side, edge noise +-12 %).
      const double r = std::hypot(x + 0.5 - r0, y + 0.5 - r0) / (0.85 * r0) * edge.at<float>(y, x);
      const double a = std::clamp((1.0 - r) / 0.3, 0.0, 1.0);  // 1 inside 0.7 R, 0 beyond R
      alpha.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(255.0 * a);
      const double v = 225.0 * shade.at<float>(y, x);
      bgr.at<cv::Vec3b>(y, x) =
          cv::Vec3b{cv::saturate_cast<std::uint8_t>(v + 10), cv::saturate_cast<std::uint8_t>(v),
                    cv::saturate_cast<std::uint8_t>(v - 5)};
    }
  }
  cv::Mat bgra;
  cv::merge(std::vector<cv::Mat>{bgr, alpha}, bgra);
  return bgra;
}

}  // namespace skytrack::sim::detail
