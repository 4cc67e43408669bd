// Defaults and validation of the simulator's configuration.
#include <cmath>
#include <skytrack/sim/config.hpp>
#include <string>

namespace skytrack::sim {
namespace {

// Collects every bad field; messages name the allowed range.
class Check {
 public:
  void fail(std::string field, std::string reason) { out_.push_back({std::move(field), std::move(reason)}); }
  // lo <= v <= hi and finite.
  void range(const std::string& field, double v, double lo, double hi) { check_range(out_, field, v, lo, hi); }
  void int_range(const std::string& field, long long v, long long lo, long long hi) {
    check_range(out_, field, static_cast<double>(v), static_cast<double>(lo), static_cast<double>(hi));
  }
  [[nodiscard]] FieldErrors take() { return std::move(out_); }

 private:
  FieldErrors out_;
};

void check_window(Check& c, const std::string& field, const Window& w) {
  c.range(field + ".start_s", w.start_s, 0.0, 1e7);
  c.range(field + ".duration_s", w.duration_s, 0.0, 1e7);
}

void check_camera(Check& c, const CameraModel& m) {
  c.int_range("camera.width_px", m.width_px, 16, kMaxSimCameraSidePx);
  c.int_range("camera.height_px", m.height_px, 16, kMaxSimCameraSidePx);
  const bool sides_ok = m.width_px >= 16 && m.width_px <= kMaxSimCameraSidePx && m.height_px >= 16 &&
                        m.height_px <= kMaxSimCameraSidePx;
  if (sides_ok && static_cast<long long>(m.width_px) * m.height_px > kMaxSimCameraPixels) {
    c.fail("camera.height_px", "width_px x height_px = " + std::to_string(static_cast<long long>(m.width_px) * m.height_px) +
                                   " pixels, more than the limit of " + std::to_string(kMaxSimCameraPixels));
  }
  c.range("camera.hfov_deg", m.hfov_deg, 0.5, 120.0);
  c.range("camera.fps", m.fps, 0.1, 1000.0);
}

void check_aircraft(Check& c, const AircraftConfig& a) {
  c.range("aircraft.altitude_m", a.altitude_m, 1.0, 20000.0);
  c.range("aircraft.x_m", a.x_m, -1e6, 1e6);
  c.range("aircraft.y_m", a.y_m, -1e6, 1e6);
  c.range("aircraft.vx_mps", a.vx_mps, -500.0, 500.0);
  c.range("aircraft.vy_mps", a.vy_mps, -500.0, 500.0);
}

void check_ground(Check& c, const GroundConfig& g) {
  c.range("ground.metres_per_pixel", g.metres_per_pixel, 1e-4, 100.0);
  c.int_range("ground.procedural_size_px", g.procedural_size_px, 256, 8192);
}

void check_path(Check& c, const PathConfig& p) {
  if (p.kind == PathKind::ellipse) {
    c.range("target.path.centre_x_m", p.centre_x_m, -1e6, 1e6);
    c.range("target.path.centre_y_m", p.centre_y_m, -1e6, 1e6);
    c.range("target.path.radius_x_m", p.radius_x_m, 1.0, 1e5);
    c.range("target.path.radius_y_m", p.radius_y_m, 1.0, 1e5);
    c.range("target.path.speed_mps", p.speed_mps, 0.1, 200.0);
    c.range("target.path.speed_variation", p.speed_variation, 0.0, 0.9);
    return;
  }
  if (p.waypoints.size() < 3) c.fail("target.path.waypoints", "needs at least 3 waypoints for a loop");
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
    const auto& w = p.waypoints[i];
    const std::string f = "target.path.waypoints[" + std::to_string(i) + "]";
    c.range(f + ".x_m", w.x_m, -1e6, 1e6);
    c.range(f + ".y_m", w.y_m, -1e6, 1e6);
    c.range(f + ".speed_mps", w.speed_mps, 0.1, 200.0);
    const auto& next = p.waypoints[(i + 1) % p.waypoints.size()];
    if (p.waypoints.size() >= 3 && std::hypot(next.x_m - w.x_m, next.y_m - w.y_m) < 0.5) {
      c.fail(f, "is less than 0.5 m from the next waypoint");
    }
  }
}

void check_decoy(Check& c, std::size_t i, const DecoyConfig& d) {
  const std::string f = "decoys[" + std::to_string(i) + "]";
  c.range(f + ".lag_s", d.lag_s, -1e6, 1e6);
  c.range(f + ".x_m", d.x_m, -1e6, 1e6);
  c.range(f + ".y_m", d.y_m, -1e6, 1e6);
  c.range(f + ".heading_deg", d.heading_deg, -3600.0, 3600.0);
  for (const double g : d.tint_bgr) {
    if (!std::isfinite(g) || g < 0.0 || g > 4.0) {
      c.range(f + ".tint_bgr", g, 0.0, 4.0);
      break;
    }
  }
}

void check_effects(Check& c, const EffectsConfig& e) {
  const auto& il = e.illumination;
  c.range("effects.illumination.gain_amplitude", il.gain_amplitude, 0.0, 0.9);
  c.range("effects.illumination.offset_amplitude", il.offset_amplitude, 0.0, 128.0);
  c.range("effects.illumination.period_s", il.period_s, 0.1, 1e6);
  const auto& v = e.vibration;
  for (std::size_t i = 0; i < v.bursts.size(); ++i) check_window(c, "effects.vibration.bursts[" + std::to_string(i) + "]", v.bursts[i]);
  c.range("effects.vibration.random_bursts_per_min", v.random_bursts_per_min, 0.0, 60.0);
  c.range("effects.vibration.random_burst_duration_s", v.random_burst_duration_s, 0.0, 10.0);
  if (v.random_bursts_per_min > 0 && v.random_burst_duration_s * v.random_bursts_per_min > 60.0) {
    c.fail("effects.vibration.random_burst_duration_s", "bursts per minute times duration exceed a minute");
  }
  c.int_range("effects.vibration.kernel_length_px", v.kernel_length_px, 1, 101);
  c.range("effects.noise_sigma", e.noise_sigma, 0.0, 100.0);
  c.range("effects.drop_probability", e.drop_probability, 0.0, 0.9);
  for (std::size_t i = 0; i < e.occluders.size(); ++i) {
    const std::string f = "effects.occluders[" + std::to_string(i) + "]";
    check_window(c, f + ".window", e.occluders[i].window);
    c.range(f + ".radius_m", e.occluders[i].radius_m, 0.1, 1000.0);
  }
}

}  // namespace

std::string_view to_string(PathKind k) { return name_of(kPathKindNames, k); }

FieldErrors SimConfig::validate() const {
  Check c;
  check_camera(c, camera);
  check_aircraft(c, aircraft);
  check_ground(c, ground);
  c.range("target.length_m", target.length_m, 0.05, 1000.0);
  check_path(c, target.path);
  for (std::size_t i = 0; i < decoys.size(); ++i) check_decoy(c, i, decoys[i]);
  check_effects(c, effects);
  return c.take();
}

SimConfig default_sim_config() { return SimConfig{}; }

}  // namespace skytrack::sim
