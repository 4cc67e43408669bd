#pragma once
// The simulated world's configuration (STYLE.md 8): plain structs, validate() names the bad field,
// load_sim_config() fills them from YAML (config/sim-default.yaml documents every field and equals
// default_sim_config(), which is what `sim:` with no file uses).
//
// World frame (metres): a flat ground plane; x to the right of the ground map (east), y down the map
// (south), z into the ground. The map's centre is the origin. Headings are in that frame: 0 = +x,
// positive toward +y (clockwise seen from above).
#include <array>
#include <cstdint>
#include <filesystem>
#include <skytrack/shared/config.hpp>
#include <skytrack/shared/enum_names.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/validation.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace skytrack::sim {

// The simulated camera's size is bounded before a frame is rendered: 8192 x 8192 BGR frames are 192 MiB
// each, and the payload keeps a ring of them.
inline constexpr int kMaxSimCameraSidePx = 4096;
inline constexpr long long kMaxSimCameraPixels = 4096LL * 3072;  // 12.6 Mpx, 36 MiB per BGR frame

struct CameraModel {
  int width_px = 640;
  int height_px = 480;
  double hfov_deg = 30.0;  // horizontal field of view; pixels are square, the vertical one follows
  double fps = 30.0;       // frame n is rendered at time n / fps seconds
  bool operator==(const CameraModel&) const = default;
};

struct AircraftConfig {
  double altitude_m = 120.0;  // above the ground plane
  double x_m = 0.0;           // over the ground at t = 0
  double y_m = 0.0;
  double vx_mps = 0.0;  // constant drift of the aircraft over the ground
  double vy_mps = 0.0;
  bool operator==(const AircraftConfig&) const = default;
};

struct GroundConfig {
  std::string image;              // an aerial still; empty = the procedural ground (needs no files)
  double metres_per_pixel = 0.1;  // scale of the map image on the ground
  bool tile = true;               // beyond the map: repeat it (true) or mirror its edges (false)
  int procedural_size_px = 2048;  // side of the procedural map (square)
  bool operator==(const GroundConfig&) const = default;
};

struct Waypoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double speed_mps = 8.0;  // speed when passing this waypoint; linear in between
  bool operator==(const Waypoint&) const = default;
};

enum class PathKind : std::uint8_t { ellipse, waypoints };
inline constexpr EnumNames<PathKind, 2> kPathKindNames{{{"ellipse", PathKind::ellipse}, {"waypoints", PathKind::waypoints}}};
[[nodiscard]] std::string_view to_string(PathKind k);

// A closed loop the target drives round and round: an ellipse, or a smooth (Catmull-Rom) curve
// through waypoints. The target's heading follows the curve's tangent, so turns rotate it.
struct PathConfig {
  PathKind kind = PathKind::ellipse;
  double centre_x_m = 0.0;    // ellipse
  double centre_y_m = -20.0;  // default: starts (bottom of the ellipse) 8 m south of nadir, in view
  double radius_x_m = 40.0;   // of a nadir camera; the far side needs ~22 deg of tilt, the ends ~18 of pan
  double radius_y_m = 28.0;
  double speed_mps = 8.0;           // ellipse: mean speed
  double speed_variation = 0.3;     // ellipse: speed swings by +-this fraction, twice per loop
  bool clockwise = true;            // ellipse: direction of travel seen from above
  std::vector<Waypoint> waypoints;  // kind == waypoints: at least 3
  bool operator==(const PathConfig&) const = default;
};

struct TargetConfig {
  std::string image;  // a patch (PNG with alpha or any image), front pointing to +x; empty = procedural car
  double length_m = 4.5;  // the patch's width (its long, forward side) on the ground
  PathConfig path;
  bool operator==(const TargetConfig&) const = default;
};

// A look-alike: the target's patch, tinted, standing still or driving the target's path behind it.
struct DecoyConfig {
  bool follow_path = false;  // true: at path(t - lag_s) + (x_m, y_m); false: parked at (x_m, y_m)
  double lag_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_deg = 0.0;                       // parked decoys only
  std::array<double, 3> tint_bgr{1.0, 1.0, 1.0};  // per-channel gain on the patch
  bool operator==(const DecoyConfig&) const = default;
};

struct Window {
  double start_s = 0.0;
  double duration_s = 0.0;
  [[nodiscard]] bool contains(double t_s) const { return t_s >= start_s && t_s < start_s + duration_s; }
  bool operator==(const Window&) const = default;
};

// Slow global gain/offset drift: I' = gain(t) * I + offset(t), sinusoidal with the given period.
struct IlluminationConfig {
  double gain_amplitude = 0.08;   // gain swings 1 +- this
  double offset_amplitude = 0.0;  // grey levels
  double period_s = 30.0;
  bool operator==(const IlluminationConfig&) const = default;
};

// Motion-blur bursts (vibration): a line kernel of kernel_length_px at an angle drawn per burst.
struct VibrationConfig {
  std::vector<Window> bursts;          // fixed windows
  double random_bursts_per_min = 0.0;  // plus this many seeded random ones per minute
  double random_burst_duration_s = 0.5;
  int kernel_length_px = 9;
  bool operator==(const VibrationConfig&) const = default;
};

// A cloud drifting with the target over it for the window: the target is hidden (ground truth says so).
struct OccluderConfig {
  Window window;
  double radius_m = 5.0;
  bool operator==(const OccluderConfig&) const = default;
};

struct EffectsConfig {
  IlluminationConfig illumination;
  VibrationConfig vibration;
  double noise_sigma = 2.0;       // Gaussian sensor noise, grey levels
  double drop_probability = 0.0;  // share of frames the sensor drops (seeded per frame)
  std::vector<OccluderConfig> occluders;
  bool operator==(const EffectsConfig&) const = default;
};

struct SimConfig {
  std::uint64_t seed = 1;  // every random choice (map, noise, drops, bursts, cloud) derives from it
  CameraModel camera;
  AircraftConfig aircraft;
  GroundConfig ground;
  TargetConfig target;
  std::vector<DecoyConfig> decoys;
  EffectsConfig effects;
  bool operator==(const SimConfig&) const = default;

  // Every bad field by its dotted path, e.g. "effects.noise_sigma" or "decoys[1].tint_bgr".
  [[nodiscard]] FieldErrors validate() const;
};

// The embedded default: procedural ground and car, an elliptic loop inside the gimbal's reach.
[[nodiscard]] SimConfig default_sim_config();

// YAML text to config through the one config reader: fields left out keep their defaults; unknown keys,
// wrong types and what validate() refuses come back as "file:line: field: problem". Relative image paths
// are resolved against base_dir (the config file's folder when loading a file); `origin` names the text.
[[nodiscard]] expected<SimConfig, config::ConfigErrors> parse_sim_config(std::string_view yaml_text,
                                                                         const std::filesystem::path& base_dir,
                                                                         const std::string& origin = "(sim config)");
[[nodiscard]] expected<SimConfig, config::ConfigErrors> load_sim_config(const std::filesystem::path& file);

}  // namespace skytrack::sim
