#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <skytrack/shared/image_header.hpp>
#include <skytrack/sim/simulator.hpp>

#include "effects.hpp"
#include "geometry.hpp"
#include "path.hpp"
#include "procedural.hpp"

namespace skytrack::sim {

using detail::apply;

std::string_view to_string(SimErrc e) {
  switch (e) {
    case SimErrc::bad_config:
      return "bad sim config";
    case SimErrc::unreadable_ground_image:
      return "unreadable ground image";
    case SimErrc::unreadable_target_image:
      return "unreadable target image";
  }
  return "?";
}

namespace {

// A patch drawn on the ground: colour, alpha, and its size in metres.
struct Sprite {
  cv::Mat bgr;    // CV_8UC3
  cv::Mat alpha;  // CV_8UC1
  double metres_per_px = 0.1;
};

// Patch pixel -> world metres: centre the patch, scale, rotate by heading, move to position.
cv::Matx33d sprite_to_world(const Sprite& s, cv::Point2d position_m, double heading_rad) {
  const double c = std::cos(heading_rad) * s.metres_per_px;
  const double sn = std::sin(heading_rad) * s.metres_per_px;
  const double hx = (s.bgr.cols - 1) / 2.0;  // OpenCV pixel centres are at integer coordinates
  const double hy = (s.bgr.rows - 1) / 2.0;
  return {c, -sn, position_m.x - c * hx + sn * hy, sn, c, position_m.y - sn * hx - c * hy, 0, 0, 1};
}

// The patch's outline projected into the image (pixel corners of the patch).
std::array<cv::Point2d, 4> outline(const Sprite& s, const cv::Matx33d& patch_to_image) {
  const double w = s.bgr.cols - 0.5;
  const double h = s.bgr.rows - 0.5;
  return {apply(patch_to_image, {-0.5, -0.5}), apply(patch_to_image, {w, -0.5}),
          apply(patch_to_image, {w, h}), apply(patch_to_image, {-0.5, h})};
}

cv::Rect2d bounds(const std::array<cv::Point2d, 4>& pts) {
  double x0 = pts[0].x, x1 = pts[0].x, y0 = pts[0].y, y1 = pts[0].y;
  for (const auto& p : pts) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

// Alpha-blends the warped sprite into `image`, touching only the pixels its outline covers.
void draw_sprite(cv::Mat& image, const Sprite& s, const cv::Matx33d& patch_to_image) {
  const cv::Rect2d box = bounds(outline(s, patch_to_image));
  const cv::Rect roi =
      cv::Rect{cv::Point{static_cast<int>(std::floor(box.x)) - 1, static_cast<int>(std::floor(box.y)) - 1},
               cv::Point{static_cast<int>(std::ceil(box.br().x)) + 1,
                         static_cast<int>(std::ceil(box.br().y)) + 1}} &
      cv::Rect{0, 0, image.cols, image.rows};
  if (roi.empty()) return;
  const cv::Matx33d shift{1, 0, -static_cast<double>(roi.x), 0, 1, -static_cast<double>(roi.y), 0, 0, 1};
  const cv::Matx33d h = shift * patch_to_image;
  cv::Mat colour, alpha;
  cv::warpPerspective(s.bgr, colour, h, roi.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpPerspective(s.alpha, alpha, h, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar{0});
  cv::Mat dst = image(roi);
  for (int y = 0; y < roi.height; ++y) {
    const auto* a = alpha.ptr<std::uint8_t>(y);
    const auto* c = colour.ptr<std::uint8_t>(y);
    auto* d = dst.ptr<std::uint8_t>(y);
    for (int x = 0; x < roi.width; ++x) {
      const unsigned w = a[x];
      if (w == 0) continue;
      for (int k = 0; k < 3; ++k) {
        d[3 * x + k] =
            static_cast<std::uint8_t>((c[3 * x + k] * w + d[3 * x + k] * (255U - w) + 127U) / 255U);
      }
    }
  }
}

// Splits a BGR/BGRA/grey image into a colour sprite; without alpha the whole patch is opaque.
Sprite make_sprite(const cv::Mat& image, double length_m) {
  Sprite s;
  if (image.channels() == 4) {
    std::vector<cv::Mat> ch;
    cv::split(image, ch);
    s.alpha = ch[3];
    cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2]}, s.bgr);
  } else if (image.channels() == 1) {
    cv::cvtColor(image, s.bgr, cv::COLOR_GRAY2BGR);
    s.alpha = cv::Mat(image.size(), CV_8U, cv::Scalar{255});
  } else {
    s.bgr = image.clone();
    s.alpha = cv::Mat(image.size(), CV_8U, cv::Scalar{255});
  }
  s.metres_per_px = length_m / s.bgr.cols;
  return s;
}

// Pre-shrinks a sprite to about the scale it is seen at (INTER_AREA), so the per-frame bilinear
// warp does not alias its details away.
Sprite at_scale(const Sprite& s, double ground_m_per_image_px) {
  const double factor = s.metres_per_px / ground_m_per_image_px;
  if (factor >= 0.9) return s;
  Sprite out;
  const cv::Size size{std::max(4, cvRound(s.bgr.cols * factor)), std::max(4, cvRound(s.bgr.rows * factor))};
  cv::resize(s.bgr, out.bgr, size, 0, 0, cv::INTER_AREA);
  cv::resize(s.alpha, out.alpha, size, 0, 0, cv::INTER_AREA);
  out.metres_per_px = s.metres_per_px * s.bgr.cols / size.width;
  return out;
}

Sprite tinted(const Sprite& s, const std::array<double, 3>& gain) {
  Sprite out = s;
  out.bgr = s.bgr.clone();
  cv::multiply(s.bgr, cv::Scalar{gain[0], gain[1], gain[2]}, out.bgr);
  return out;
}

}  // namespace

struct Simulator::Impl {
  SimConfig config;
  detail::TargetPath path;
  double f_px = 0.0;
  cv::Matx33d k;
  cv::Mat map;
  cv::Matx33d world_to_map;  // world metres -> map pixels
  int border = cv::BORDER_WRAP;
  Sprite target;
  std::vector<Sprite> decoys;
  Sprite cloud;
  cv::Mat noise_bank;  // CV_16SC3, see effects.hpp

  explicit Impl(const SimConfig& c) : config{c}, path{c.target.path} {}

  [[nodiscard]] cv::Point2d aircraft_at(double t) const {
    return {config.aircraft.x_m + config.aircraft.vx_mps * t,
            config.aircraft.y_m + config.aircraft.vy_mps * t};
  }
  [[nodiscard]] static GimbalAngles clamp(GimbalAngles a) {
    const double m = max_angle_rad();
    return {std::clamp(a.pan_rad, -m, m), std::clamp(a.tilt_rad, -m, m)};
  }
  [[nodiscard]] detail::PathState decoy_state(const DecoyConfig& d, double t) const {
    if (!d.follow_path) return {{d.x_m, d.y_m}, d.heading_deg * std::numbers::pi / 180.0, 0.0};
    detail::PathState s = path.at(t - d.lag_s);
    s.position_m += cv::Point2d{d.x_m, d.y_m};
    return s;
  }
  [[nodiscard]] bool occluded(double t) const {
    return std::any_of(config.effects.occluders.begin(), config.effects.occluders.end(),
                       [&](const OccluderConfig& o) { return o.window.contains(t); });
  }

  [[nodiscard]] GroundTruth truth(std::uint64_t index, double t, GimbalAngles pointing) const {
    GroundTruth g;
    g.frame_index = index;
    g.time_s = t;
    g.gimbal = clamp(pointing);
    const cv::Point2d a = aircraft_at(t);
    const cv::Matx33d h = detail::ground_to_image(k, g.gimbal, a, config.aircraft.altitude_m);
    const detail::PathState s = path.at(t);
    g.target_ground_m = s.position_m;
    g.target_heading_rad = s.heading_rad;
    g.target_speed_mps = s.speed_mps;
    g.target_centre_px = apply(h, s.position_m);
    g.target_box_px = bounds(outline(target, h * sprite_to_world(target, s.position_m, s.heading_rad)));
    g.in_view = g.target_centre_px.x >= 0 && g.target_centre_px.y >= 0 &&
                g.target_centre_px.x < config.camera.width_px &&
                g.target_centre_px.y < config.camera.height_px;
    g.occluded = occluded(t);
    g.visible = g.in_view && !g.occluded;
    g.centring = detail::centring(s.position_m, a, config.aircraft.altitude_m);
    const auto il = detail::illumination_at(config.effects.illumination, t);
    g.illumination_gain = il.gain;
    g.illumination_offset = il.offset;
    g.blurred = detail::burst_at(config.effects.vibration, config.seed, t) >= 0;
    g.dropped = detail::dropped(config.effects.drop_probability, config.seed, index);
    for (const auto& d : config.decoys) g.decoy_centres_px.push_back(apply(h, decoy_state(d, t).position_m));
    return g;
  }
};

Simulator::Simulator(std::unique_ptr<Impl> impl) : impl_{std::move(impl)} {}
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;
Simulator::~Simulator() = default;

expected<Simulator, SimError> Simulator::create(const SimConfig& config) {
  if (const auto bad = config.validate(); !bad.empty()) return unexpected(SimError{SimErrc::bad_config, to_string(bad)});
  auto impl = std::make_unique<Impl>(config);
  const auto& cam = config.camera;
  impl->f_px = cam.width_px / 2.0 / std::tan(cam.hfov_deg * std::numbers::pi / 360.0);
  impl->k = detail::intrinsics(impl->f_px, cam.width_px, cam.height_px);
  const double mpp = config.ground.metres_per_pixel;
  if (config.ground.image.empty()) {
    impl->map =
        detail::procedural_ground(config.seed, config.ground.procedural_size_px, mpp, impl->path.polyline());
  } else {
    // Checked from the header first (a small file may claim 30000 x 30000 px): no larger than the biggest
    // procedural ground (8192 px a side, 192 MiB in BGR).
    if (auto ok = check_image_file(config.ground.image, {8192, 8192, 8192ULL * 8192ULL}); !ok) {
      return unexpected(SimError{SimErrc::unreadable_ground_image, "ground.image: " + ok.error()});
    }
    impl->map = cv::imread(config.ground.image, cv::IMREAD_COLOR);
    if (impl->map.empty()) {
      return unexpected(
          SimError{SimErrc::unreadable_ground_image, "ground.image: cannot read " + config.ground.image});
    }
  }
  impl->border = config.ground.tile ? cv::BORDER_WRAP : cv::BORDER_REFLECT_101;
  impl->world_to_map = {1 / mpp, 0, (impl->map.cols - 1) / 2.0, 0, 1 / mpp, (impl->map.rows - 1) / 2.0, 0,
                        0,       1};

  cv::Mat patch;
  if (config.target.image.empty()) {
    patch = detail::procedural_car(config.seed);
  } else {
    if (auto ok = check_image_file(config.target.image, {2048, 2048, 2048ULL * 2048ULL}); !ok) {
      return unexpected(SimError{SimErrc::unreadable_target_image, "target.image: " + ok.error()});
    }
    patch = cv::imread(config.target.image, cv::IMREAD_UNCHANGED);
    if (patch.empty() || patch.depth() != CV_8U) {
      return unexpected(SimError{SimErrc::unreadable_target_image,
                                 "target.image: cannot read " + config.target.image + " as an 8-bit image"});
    }
  }
  const double nadir_m_per_px = config.aircraft.altitude_m / impl->f_px;
  impl->target = at_scale(make_sprite(patch, config.target.length_m), nadir_m_per_px);
  for (const auto& d : config.decoys) impl->decoys.push_back(tinted(impl->target, d.tint_bgr));
  impl->cloud = make_sprite(detail::procedural_cloud(config.seed, 192), 1.0);
  impl->noise_bank =
      detail::make_noise_bank({cam.width_px, cam.height_px}, 3, config.effects.noise_sigma, config.seed);
  return Simulator{std::move(impl)};
}

Rendered Simulator::render(std::uint64_t frame_index, double time_s, GimbalAngles pointing) const {
  const Impl& m = *impl_;
  Rendered out;
  out.truth = m.truth(frame_index, time_s, pointing);
  if (out.truth.dropped) return out;
  const auto& cam = m.config.camera;
  const cv::Matx33d h =
      detail::ground_to_image(m.k, out.truth.gimbal, m.aircraft_at(time_s), m.config.aircraft.altitude_m);
  cv::warpPerspective(m.map, out.image, h * m.world_to_map.inv(), cv::Size{cam.width_px, cam.height_px},
                      cv::INTER_LINEAR, m.border);
  for (std::size_t i = 0; i < m.decoys.size(); ++i) {
    const detail::PathState s = m.decoy_state(m.config.decoys[i], time_s);
    draw_sprite(out.image, m.decoys[i], h * sprite_to_world(m.decoys[i], s.position_m, s.heading_rad));
  }
  const cv::Point2d target_m = out.truth.target_ground_m;
  draw_sprite(out.image, m.target, h * sprite_to_world(m.target, target_m, out.truth.target_heading_rad));
  for (const auto& o : m.config.effects.occluders) {
    if (!o.window.contains(time_s)) continue;
    Sprite cloud = m.cloud;
    cloud.metres_per_px = 2.0 * o.radius_m / detail::kCloudOpaqueFraction / cloud.bgr.cols;
    draw_sprite(out.image, cloud, h * sprite_to_world(cloud, target_m, 0.0));
  }
  const auto& fx = m.config.effects;
  detail::apply_illumination(out.image, {out.truth.illumination_gain, out.truth.illumination_offset});
  if (const auto burst = detail::burst_at(fx.vibration, m.config.seed, time_s); burst >= 0) {
    detail::apply_motion_blur(out.image, fx.vibration.kernel_length_px, m.config.seed, burst);
  }
  detail::apply_noise(out.image, m.noise_bank, m.config.seed, frame_index);
  return out;
}

GroundTruth Simulator::truth(std::uint64_t frame_index, double time_s, GimbalAngles pointing) const {
  return impl_->truth(frame_index, time_s, pointing);
}

GimbalAngles Simulator::centring_angles(double time_s) const {
  return detail::centring(impl_->path.at(time_s).position_m, impl_->aircraft_at(time_s),
                          impl_->config.aircraft.altitude_m);
}

const SimConfig& Simulator::config() const { return impl_->config; }
double Simulator::focal_length_px() const { return impl_->f_px; }
double Simulator::loop_period_s() const { return impl_->path.period_s(); }
const cv::Mat& Simulator::target_patch() const { return impl_->target.bgr; }
const cv::Mat& Simulator::target_mask() const { return impl_->target.alpha; }
const cv::Mat& Simulator::ground_map() const { return impl_->map; }

}  // namespace skytrack::sim
