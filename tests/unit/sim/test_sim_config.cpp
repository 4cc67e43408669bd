// SimConfig: validate() names every bad field; YAML loading refuses unknown keys and bad types by
// name; config/sim-default.yaml equals the embedded default.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <skytrack/sim/config.hpp>
#include <skytrack/test/paths.hpp>
#include <string>
#include <vector>

namespace {

using skytrack::sim::SimConfig;

struct BadCase {
  std::string field;
  std::function<void(SimConfig&)> spoil;
};

TEST(SimConfig, DefaultIsValid) { EXPECT_TRUE(skytrack::sim::default_sim_config().validate().empty()); }

// Each case spoils one field of the default; validate() must name exactly that field, with a message.
void expect_each_names_its_field(const std::vector<BadCase>& cases) {
  for (const auto& bad : cases) {
    SimConfig c = skytrack::sim::default_sim_config();
    bad.spoil(c);
    const auto r = c.validate();
    ASSERT_EQ(r.size(), 1U) << bad.field << ": " << skytrack::to_string(r);
    EXPECT_EQ(r.front().field, bad.field) << skytrack::to_string(r);
    EXPECT_FALSE(r.front().message.empty());
  }
}

TEST(SimConfig, ValidateNamesEveryBadCameraAircraftAndGroundField) {
  expect_each_names_its_field({
      {"camera.width_px", [](SimConfig& c) { c.camera.width_px = 0; }},
      {"camera.height_px", [](SimConfig& c) { c.camera.height_px = 100000; }},
      {"camera.width_px", [](SimConfig& c) { c.camera.width_px = 8192; }},  // the issue's 8192 x 8192 camera
      {"camera.height_px",  // each side within the limit, the frame not
       [](SimConfig& c) {
         c.camera.width_px = 4096;
         c.camera.height_px = 4096;
       }},
      {"camera.hfov_deg", [](SimConfig& c) { c.camera.hfov_deg = 0.0; }},
      {"camera.fps", [](SimConfig& c) { c.camera.fps = -1; }},
      {"aircraft.altitude_m", [](SimConfig& c) { c.aircraft.altitude_m = 0.5; }},
      {"aircraft.x_m", [](SimConfig& c) { c.aircraft.x_m = std::nan(""); }},
      {"aircraft.y_m", [](SimConfig& c) { c.aircraft.y_m = 1e9; }},
      {"aircraft.vx_mps", [](SimConfig& c) { c.aircraft.vx_mps = 1000; }},
      {"aircraft.vy_mps", [](SimConfig& c) { c.aircraft.vy_mps = -1000; }},
      {"ground.metres_per_pixel", [](SimConfig& c) { c.ground.metres_per_pixel = 0; }},
      {"ground.procedural_size_px", [](SimConfig& c) { c.ground.procedural_size_px = 10; }},
  });
}

TEST(SimConfig, ValidateNamesEveryBadTargetAndPathField) {
  using skytrack::sim::PathKind;
  expect_each_names_its_field({
      {"target.length_m", [](SimConfig& c) { c.target.length_m = 0; }},
      {"target.path.centre_x_m", [](SimConfig& c) { c.target.path.centre_x_m = 1e9; }},
      {"target.path.centre_y_m", [](SimConfig& c) { c.target.path.centre_y_m = -1e9; }},
      {"target.path.radius_x_m", [](SimConfig& c) { c.target.path.radius_x_m = 0.1; }},
      {"target.path.radius_y_m", [](SimConfig& c) { c.target.path.radius_y_m = -3; }},
      {"target.path.speed_mps", [](SimConfig& c) { c.target.path.speed_mps = 0; }},
      {"target.path.speed_variation", [](SimConfig& c) { c.target.path.speed_variation = 1.5; }},
      {"target.path.waypoints",
       [](SimConfig& c) {
         c.target.path.kind = PathKind::waypoints;
         c.target.path.waypoints = {{0, 0, 5}, {10, 0, 5}};
       }},
      {"target.path.waypoints[1].speed_mps",
       [](SimConfig& c) {
         c.target.path.kind = PathKind::waypoints;
         c.target.path.waypoints = {{0, 0, 5}, {10, 0, 0}, {0, 10, 5}};
       }},
      {"target.path.waypoints[2].x_m",
       [](SimConfig& c) {
         c.target.path.kind = PathKind::waypoints;
         c.target.path.waypoints = {{0, 0, 5}, {10, 0, 5}, {1e9, 10, 5}};
       }},
      {"target.path.waypoints[0]",  // two waypoints on top of each other
       [](SimConfig& c) {
         c.target.path.kind = PathKind::waypoints;
         c.target.path.waypoints = {{0, 0, 5}, {0.1, 0, 5}, {0, 10, 5}};
       }},
  });
}

TEST(SimConfig, ValidateNamesEveryBadDecoyAndEffectField) {
  expect_each_names_its_field({
      {"decoys[0].tint_bgr",
       [](SimConfig& c) {
         c.decoys.resize(1);
         c.decoys[0].tint_bgr = {1, -1, 1};
       }},
      {"decoys[1].lag_s",
       [](SimConfig& c) {
         c.decoys.resize(2);
         c.decoys[1].lag_s = 1e9;
       }},
      {"decoys[0].heading_deg",
       [](SimConfig& c) {
         c.decoys.resize(1);
         c.decoys[0].heading_deg = 1e5;
       }},
      {"decoys[0].x_m",
       [](SimConfig& c) {
         c.decoys.resize(1);
         c.decoys[0].x_m = 1e9;
       }},
      {"effects.illumination.gain_amplitude",
       [](SimConfig& c) { c.effects.illumination.gain_amplitude = 1.0; }},
      {"effects.illumination.offset_amplitude",
       [](SimConfig& c) { c.effects.illumination.offset_amplitude = -1; }},
      {"effects.illumination.period_s", [](SimConfig& c) { c.effects.illumination.period_s = 0; }},
      {"effects.vibration.bursts[0].duration_s",
       [](SimConfig& c) { c.effects.vibration.bursts = {{.start_s = 1, .duration_s = -1}}; }},
      {"effects.vibration.random_bursts_per_min",
       [](SimConfig& c) { c.effects.vibration.random_bursts_per_min = 100; }},
      {"effects.vibration.random_burst_duration_s",
       [](SimConfig& c) {
         c.effects.vibration.random_bursts_per_min = 50;
         c.effects.vibration.random_burst_duration_s = 5;
       }},
      {"effects.vibration.kernel_length_px", [](SimConfig& c) { c.effects.vibration.kernel_length_px = 0; }},
      {"effects.noise_sigma", [](SimConfig& c) { c.effects.noise_sigma = -2; }},
      {"effects.drop_probability", [](SimConfig& c) { c.effects.drop_probability = 1.0; }},
      {"effects.occluders[0].window.start_s",
       [](SimConfig& c) {
         c.effects.occluders.resize(1);
         c.effects.occluders[0].window = {.start_s = -5, .duration_s = 2};
       }},
      {"effects.occluders[0].radius_m",
       [](SimConfig& c) {
         c.effects.occluders.resize(1);
         c.effects.occluders[0].radius_m = 0;
       }},
  });
}

TEST(SimConfig, EmbeddedDefaultEqualsTheDocumentedFile) {
  const auto file = skytrack::test::source_dir() / "config" / "sim-default.yaml";
  const auto loaded = skytrack::sim::load_sim_config(file);
  ASSERT_TRUE(loaded) << skytrack::config::to_string(loaded.error());
  EXPECT_TRUE(*loaded == skytrack::sim::default_sim_config());
}

TEST(SimConfig, YamlFillsNestedFieldsAndResolvesPaths) {
  const auto c = skytrack::sim::parse_sim_config(R"(
seed: 42
camera: {width_px: 320, fps: 15}
ground: {image: maps/a.png, tile: false}
target:
  path:
    kind: waypoints
    waypoints:
      - {x_m: 0, y_m: 0, speed_mps: 5}
      - {x_m: 20, y_m: 0}
      - {x_m: 10, y_m: 15, speed_mps: 9}
decoys:
  - {x_m: 3, y_m: 4, tint_bgr: [1.1, 1.0, 0.9]}
effects:
  vibration: {bursts: [{start_s: 2, duration_s: 1}]}
  occluders: [{window: {start_s: 5, duration_s: 2}, radius_m: 6}]
)",
                                                 "/cfg");
  ASSERT_TRUE(c) << skytrack::config::to_string(c.error());
  EXPECT_EQ(c->seed, 42U);
  EXPECT_EQ(c->camera.width_px, 320);
  EXPECT_EQ(c->camera.height_px, 480);  // untouched default
  EXPECT_EQ(c->camera.fps, 15.0);
  EXPECT_EQ(c->ground.image, "/cfg/maps/a.png");
  EXPECT_FALSE(c->ground.tile);
  ASSERT_EQ(c->target.path.waypoints.size(), 3U);
  EXPECT_EQ(c->target.path.waypoints[1].speed_mps, 8.0);  // default speed of a waypoint
  ASSERT_EQ(c->decoys.size(), 1U);
  EXPECT_DOUBLE_EQ(c->decoys[0].tint_bgr[2], 0.9);
  ASSERT_EQ(c->effects.vibration.bursts.size(), 1U);
  ASSERT_EQ(c->effects.occluders.size(), 1U);
  EXPECT_EQ(c->effects.occluders[0].window.duration_s, 2.0);
}

TEST(SimConfig, YamlRefusesUnknownKeysAndBadValuesByName) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"camera: {widht_px: 3}", "camera.widht_px"},
      {"colour: red", "colour"},
      {"camera: {fps: fast}", "camera.fps"},
      {"target: {path: {kind: spiral}}", "target.path.kind"},
      {"target: {path: {waypoints: [{x_m: 1, z_m: 2}]}}", "target.path.waypoints[0].z_m"},
      {"decoys: [{tint_bgr: [1, 2]}]", "decoys[0].tint_bgr"},
      {"decoys: {x_m: 1}", "decoys"},
      {"effects: {occluders: [{window: {start_s: 1, duration_s: 1, end_s: 3}}]}",
       "effects.occluders[0].window.end_s"},
      {"effects: {noise_sigma: -1}", "effects.noise_sigma"},  // parsed, then validate() names it
      {"camera: [1, 2]", "camera"},
      {"seed: [1]", "seed"},
  };
  for (const auto& [text, field] : cases) {
    const auto c = skytrack::sim::parse_sim_config(text, ".", "sim.yaml");
    ASSERT_FALSE(c) << text;
    ASSERT_EQ(c.error().size(), 1U) << text << " -> " << skytrack::config::to_string(c.error());
    EXPECT_EQ(c.error().front().field, field) << text << " -> " << skytrack::config::to_string(c.error());
    EXPECT_EQ(c.error().front().to_string().rfind("sim.yaml:1: " + field + ": ", 0), 0U) << c.error().front().to_string();
  }
}

TEST(SimConfig, MalformedYamlAndMissingFileAreErrors) {
  const auto broken = skytrack::sim::parse_sim_config("camera: {width_px: 3", ".");
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.error().front().message.find("YAML syntax error"), std::string::npos);
  const auto missing = skytrack::sim::load_sim_config("/nonexistent/sim.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(skytrack::config::to_string(missing.error()), "/nonexistent/sim.yaml: no such file\n");
}

}  // namespace
