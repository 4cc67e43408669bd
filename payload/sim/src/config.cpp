// Defaults and validation of the simulator's configuration.
#include <cmath>
#include <skytrack/sim/config.hpp>
#include <string>

namespace skytrack::sim {
namespace {

using Result = expected<void, SimConfigError>;

[[nodiscard]] Result bad(std::string field, std::string reason) {
  return unexpected(SimConfigError{std::move(field), std::move(reason)});
}

// Checks lo <= v <= hi and finite; the message names the range.
[[nodiscard]] Result range(const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    return bad(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                          std::to_string(v));
  }
  return {};
}

[[nodiscard]] Result check_window(const std::string& field, const Window& w) {
  if (auto r = range(field + ".start_s", w.start_s, 0.0, 1e7); !r) return r;
  return range(field + ".duration_s", w.duration_s, 0.0, 1e7);
}

[[nodiscard]] Result check_camera(const CameraModel& c) {
  if (c.width_px < 16 || c.width_px > 8192) return bad("camera.width_px", "must be in [16, 8192]");
  if (c.height_px < 16 || c.height_px > 8192) return bad("camera.height_px", "must be in [16, 8192]");
  if (auto r = range("camera.hfov_deg", c.hfov_deg, 0.5, 120.0); !r) return r;
  return range("camera.fps", c.fps, 0.1, 1000.0);
}

[[nodiscard]] Result check_aircraft(const AircraftConfig& a) {
  if (auto r = range("aircraft.altitude_m", a.altitude_m, 1.0, 20000.0); !r) return r;
  for (auto [name, v] : {std::pair{"x_m", a.x_m}, {"y_m", a.y_m}}) {
    if (auto r = range(std::string{"aircraft."} + name, v, -1e6, 1e6); !r) return r;
  }
  for (auto [name, v] : {std::pair{"vx_mps", a.vx_mps}, {"vy_mps", a.vy_mps}}) {
    if (auto r = range(std::string{"aircraft."} + name, v, -500.0, 500.0); !r) return r;
  }
  return {};
}

[[nodiscard]] Result check_ground(const GroundConfig& g) {
  if (auto r = range("ground.metres_per_pixel", g.metres_per_pixel, 1e-4, 100.0); !r) return r;
  if (g.procedural_size_px < 256 || g.procedural_size_px > 8192) {
    return bad("ground.procedural_size_px", "must be in [256, 8192]");
  }
  return {};
}

[[nodiscard]] Result check_path(const PathConfig& p) {
  if (p.kind == PathKind::ellipse) {
    if (auto r = range("target.path.centre_x_m", p.centre_x_m, -1e6, 1e6); !r) return r;
    if (auto r = range("target.path.centre_y_m", p.centre_y_m, -1e6, 1e6); !r) return r;
    if (auto r = range("target.path.radius_x_m", p.radius_x_m, 1.0, 1e5); !r) return r;
    if (auto r = range("target.path.radius_y_m", p.radius_y_m, 1.0, 1e5); !r) return r;
    if (auto r = range("target.path.speed_mps", p.speed_mps, 0.1, 200.0); !r) return r;
    return range("target.path.speed_variation", p.speed_variation, 0.0, 0.9);
  }
  if (p.waypoints.size() < 3) return bad("target.path.waypoints", "needs at least 3 waypoints for a loop");
  for (std::size_t i = 0; i < p.waypoints.size(); ++i) {
    const auto& w = p.waypoints[i];
    const std::string f = "target.path.waypoints[" + std::to_string(i) + "]";
    if (auto r = range(f + ".x_m", w.x_m, -1e6, 1e6); !r) return r;
    if (auto r = range(f + ".y_m", w.y_m, -1e6, 1e6); !r) return r;
    if (auto r = range(f + ".speed_mps", w.speed_mps, 0.1, 200.0); !r) return r;
    const auto& next = p.waypoints[(i + 1) % p.waypoints.size()];
    if (std::hypot(next.x_m - w.x_m, next.y_m - w.y_m) < 0.5) {
      return bad(f, "is less than 0.5 m from the next waypoint");
    }
  }
  return {};
}

[[nodiscard]] Result check_decoy(std::size_t i, const DecoyConfig& d) {
  const std::string f = "decoys[" + std::to_string(i) + "]";
  if (auto r = range(f + ".lag_s", d.lag_s, -1e6, 1e6); !r) return r;
  if (auto r = range(f + ".x_m", d.x_m, -1e6, 1e6); !r) return r;
  if (auto r = range(f + ".y_m", d.y_m, -1e6, 1e6); !r) return r;
  if (auto r = range(f + ".heading_deg", d.heading_deg, -3600.0, 3600.0); !r) return r;
  for (double g : d.tint_bgr) {
    if (auto r = range(f + ".tint_bgr", g, 0.0, 4.0); !r) return r;
  }
  return {};
}

[[nodiscard]] Result check_effects(const EffectsConfig& e) {
  const auto& il = e.illumination;
  if (auto r = range("effects.illumination.gain_amplitude", il.gain_amplitude, 0.0, 0.9); !r) return r;
  if (auto r = range("effects.illumination.offset_amplitude", il.offset_amplitude, 0.0, 128.0); !r) return r;
  if (auto r = range("effects.illumination.period_s", il.period_s, 0.1, 1e6); !r) return r;
  const auto& v = e.vibration;
  for (std::size_t i = 0; i < v.bursts.size(); ++i) {
    if (auto r = check_window("effects.vibration.bursts[" + std::to_string(i) + "]", v.bursts[i]); !r)
      return r;
  }
  if (auto r = range("effects.vibration.random_bursts_per_min", v.random_bursts_per_min, 0.0, 60.0); !r) {
    return r;
  }
  if (auto r = range("effects.vibration.random_burst_duration_s", v.random_burst_duration_s, 0.0, 10.0); !r) {
    return r;
  }
  if (v.random_bursts_per_min > 0 && v.random_burst_duration_s * v.random_bursts_per_min > 60.0) {
    return bad("effects.vibration.random_burst_duration_s",
               "bursts per minute times duration exceed a minute");
  }
  if (v.kernel_length_px < 1 || v.kernel_length_px > 101) {
    return bad("effects.vibration.kernel_length_px", "must be in [1, 101]");
  }
  if (auto r = range("effects.noise_sigma", e.noise_sigma, 0.0, 100.0); !r) return r;
  if (auto r = range("effects.drop_probability", e.drop_probability, 0.0, 0.9); !r) return r;
  for (std::size_t i = 0; i < e.occluders.size(); ++i) {
    const std::string f = "effects.occluders[" + std::to_string(i) + "]";
    if (auto r = check_window(f + ".window", e.occluders[i].window); !r) return r;
    if (auto r = range(f + ".radius_m", e.occluders[i].radius_m, 0.1, 1000.0); !r) return r;
  }
  return {};
}

}  // namespace

std::string_view to_string(PathKind k) { return k == PathKind::ellipse ? "ellipse" : "waypoints"; }

expected<void, SimConfigError> SimConfig::validate() const {
  if (auto r = check_camera(camera); !r) return r;
  if (auto r = check_aircraft(aircraft); !r) return r;
  if (auto r = check_ground(ground); !r) return r;
  if (auto r = range("target.length_m", target.length_m, 0.05, 1000.0); !r) return r;
  if (auto r = check_path(target.path); !r) return r;
  for (std::size_t i = 0; i < decoys.size(); ++i) {
    if (auto r = check_decoy(i, decoys[i]); !r) return r;
  }
  return check_effects(effects);
}

SimConfig default_sim_config() { return SimConfig{}; }

}  // namespace skytrack::sim
