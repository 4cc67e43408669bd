// Synthetic footage with the paper's invariances: a textured object moving on textured ground, turning
// through 360°, changing brightness, hidden for some frames, then re-detected. Seeded; the seed is printed.
#include <skytrack/tracking/tracker.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include "synthetic_scene.hpp"

namespace skytrack::tracking {
namespace {

using test::SceneObject;
using test::SyntheticScene;

std::uint32_t seed_from_env() {
  const char* s = std::getenv("SKYTRACK_TEST_SEED");
  return s ? static_cast<std::uint32_t>(std::strtoul(s, nullptr, 10)) : 424242u;
}

struct SceneRun {
  int visible = 0;
  int within_5px = 0;
  int hidden_found = 0;           // "found" claimed while the object was hidden
  int frames_to_redetect = -1;    // after it re-appears
  double worst_angle_err_deg = 0.0;
};

// 240 frames of a figure of eight, 1.5° of turn a frame (360° in all), hidden in frames [150, 170);
// `frames` < 240 plays only the start.
SceneRun run(const Params& params, std::uint32_t seed, bool colour, cv::Size size, int frames = 240) {
  SyntheticScene scene(seed, size, size.width / 12);
  Tracker tracker(params);
  const int hide_from = 150;
  const int hide_to = 170;
  auto object_at = [&](int i) {
    const double a = 2.0 * std::numbers::pi * i / 240.0;
    SceneObject o;
    o.centre = {0.5 * size.width + 0.25 * size.width * std::sin(a),
                0.5 * size.height + 0.22 * size.height * std::sin(2.0 * a)};
    o.angle_deg = 1.5 * i;
    o.hidden = i >= hide_from && i < hide_to;
    return o;
  };
  auto gain_at = [&](int i) { return 1.0 + 0.3 * std::sin(2.0 * std::numbers::pi * i / 97.0); };
  const SceneObject first = object_at(0);
  EXPECT_TRUE(tracker.init(scene.render(first, 1.0, 0.0, colour), scene.box_at(first.centre), 0.0).has_value());
  SceneRun out;
  for (int i = 1; i < frames; ++i) {
    const SceneObject o = object_at(i);
    const auto r = tracker.update(scene.render(o, gain_at(i), 20.0 * std::cos(i / 30.0), colour), i / 30.0);
    EXPECT_TRUE(r.has_value());
    if (!r) break;
    EXPECT_TRUE(r->kalman.x.allFinite());
    if (std::getenv("SKYTRACK_TEST_VERBOSE"))
      std::cout << i << " hidden=" << o.hidden << " found=" << r->found << " state=" << to_string(r->state)
                << " err=" << std::hypot(r->position.x - o.centre.x, r->position.y - o.centre.y)
                << " score=" << r->score << " angle=" << r->rotation_deg << "/" << o.angle_deg << "\n";
    if (o.hidden) {
      out.hidden_found += r->found ? 1 : 0;
      continue;
    }
    ++out.visible;
    const double err = std::hypot(r->position.x - o.centre.x, r->position.y - o.centre.y);
    if (r->found && err <= 5.0) ++out.within_5px;
    if (i >= hide_to && out.frames_to_redetect < 0 && r->found && err <= 5.0) out.frames_to_redetect = i - hide_to;
    if (r->found) {
      const double d = std::remainder(r->rotation_deg - o.angle_deg, 360.0);
      out.worst_angle_err_deg = std::max(out.worst_angle_err_deg, std::abs(d));
    }
  }
  return out;
}

// The default preset's ZNCC template (Params::appearance = Zncc: its rotation bank, which the correlation
// filter's re-detection uses) follows the object through a whole turn: the correlation filter itself
// models no rotation.
Params zncc_defaults() {
  Params p = Params::defaults();
  p.appearance = AppearanceModel::Zncc;
  return p;
}

TEST(Synthetic, DefaultZnccTemplateTracksThroughTurnBrightnessAndOcclusion) {
  const std::uint32_t seed = seed_from_env();
  std::cout << "seed=" << seed << " (SKYTRACK_TEST_SEED replays)\n";
  for (const bool colour : {false, true}) {
    const SceneRun r = run(zncc_defaults(), seed, colour, {480, 360});
    std::cout << "colour=" << colour << " visible=" << r.visible << " within5=" << r.within_5px
              << " hidden_found=" << r.hidden_found << " redetect_after=" << r.frames_to_redetect
              << " worst_angle_err=" << r.worst_angle_err_deg << "\n";
    EXPECT_GE(r.within_5px, r.visible * 97 / 100);
    EXPECT_EQ(r.hidden_found, 0);
    EXPECT_GE(r.frames_to_redetect, 0);
    EXPECT_LE(r.frames_to_redetect, 1);  // found again in the first frame or the next
    EXPECT_LE(r.worst_angle_err_deg, 6.0);
  }
}

}  // namespace
}  // namespace skytrack::tracking
