// Tracker: every bad input gives its TrackError, the state machine, the growing window, the presets.
#include <skytrack/tracking/tracker.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>
#include <cstdlib>
#include <limits>
#include <optional>
#include <vector>

#include "synthetic_scene.hpp"

namespace skytrack::tracking {
namespace {

using test::SceneObject;
using test::SyntheticScene;

constexpr double kFrameS = 1.0 / 30.0;

TEST(Params, PresetsValidate) {
  EXPECT_TRUE(Params::paper().validate().empty()) << skytrack::to_string(Params::paper().validate());
  EXPECT_TRUE(Params::defaults().validate().empty()) << skytrack::to_string(Params::defaults().validate());
}

TEST(Params, PaperPresetIsThePaper) {
  const Params p = Params::paper();
  EXPECT_EQ(p.rotation_copies, 36);
  EXPECT_EQ(p.rotation_copy_mode, RotationCopies::ZeroCorners);
  EXPECT_EQ(p.detection, DetectionRule::CentroidAboveThreshold);
  EXPECT_DOUBLE_EQ(p.match_threshold, 0.9);
  EXPECT_DOUBLE_EQ(p.kalman_sigma, 0.4);
  EXPECT_DOUBLE_EQ(p.measurement_var_px2, 1.0);
  EXPECT_EQ(p.scale_count, 1);
  EXPECT_DOUBLE_EQ(p.template_update_rate, 0.0);
  EXPECT_DOUBLE_EQ(p.model_area_px, 0.0);
  EXPECT_FALSE(p.warp_window);
  EXPECT_EQ(p.pyramid_levels, 0);
  EXPECT_DOUBLE_EQ(p.template_inner_fraction, 1.0);
  EXPECT_EQ(p.appearance, AppearanceModel::Zncc);  // none of the correlation filter
  EXPECT_FALSE(p.stop_when_lost);                  // its Kalman filter keeps predicting when lost
  EXPECT_EQ(p.lost_after_misses, 1000000);         // LOST only when the window outgrows the frame
  EXPECT_DOUBLE_EQ(p.gate_chi2, 0.0);
  EXPECT_DOUBLE_EQ(p.consistent_ratio, 0.0);
}

TEST(Params, ValidateNamesTheBadField) {
  Params p = Params::defaults();
  const auto only = [](const Params& q, const std::string& field) {
    const auto bad = q.validate();
    return bad.size() == 1 && bad.front().field == field;
  };
  p.scale_count = 2;
  EXPECT_TRUE(only(p, "scale_count")) << skytrack::to_string(p.validate());
  p = Params::defaults();
  p.kalman_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(only(p, "kalman_sigma")) << skytrack::to_string(p.validate());
  p = Params::paper();
  p.pyramid_levels = 2;  // needs warp_window
  EXPECT_TRUE(only(p, "pyramid_levels")) << skytrack::to_string(p.validate());
  // The appearance model's fields: each bad one named, all of them at once.
  p = Params::defaults();
  p.colour_bins = 24;          // not a power of two
  EXPECT_TRUE(only(p, "colour_bins")) << skytrack::to_string(p.validate());
  p.scale_filter_scales = 32;  // even: no sample at the current scale
  p.cf_learning_rate = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.validate().size(), 3u) << skytrack::to_string(p.validate());
}

TEST(TrackerInput, EveryBadInputIsAClearError) {
  SyntheticScene scene(1, {160, 120}, 24);
  const cv::Mat frame = scene.render({{80, 60}});
  Tracker t;
  EXPECT_EQ(t.update(frame, 0.0).error(), TrackError::NotInitialised);
  EXPECT_EQ(t.init(cv::Mat(), {10, 10, 20, 20}, 0.0).error(), TrackError::EmptyFrame);
  EXPECT_EQ(t.init(cv::Mat(120, 160, CV_32F, cv::Scalar(0)), {10, 10, 20, 20}, 0.0).error(),
            TrackError::FrameTypeMismatch);
  EXPECT_EQ(t.init(frame, {10, 10, 0, 20}, 0.0).error(), TrackError::EmptyTemplate);
  EXPECT_EQ(t.init(frame, {0, 0, 200, 20}, 0.0).error(), TrackError::TemplateLargerThanFrame);
  EXPECT_EQ(t.init(frame, {150, 10, 20, 20}, 0.0).error(), TrackError::BoxOutsideFrame);
  EXPECT_EQ(t.init(frame, {-5, 10, 20, 20}, 0.0).error(), TrackError::BoxOutsideFrame);
  EXPECT_EQ(t.init(frame, {10, 10, 3, 20}, 0.0).error(), TrackError::TemplateTooSmall);
  const cv::Mat flat(120, 160, CV_8UC1, cv::Scalar(77));
  EXPECT_EQ(t.init(flat, {10, 10, 20, 20}, 0.0).error(), TrackError::ZeroVarianceTemplate);
  EXPECT_EQ(t.init(frame, {10, 10, 20, 20}, std::numeric_limits<double>::quiet_NaN()).error(),
            TrackError::NonFiniteInput);
  EXPECT_EQ(t.init_from_template(cv::Mat(), 0.0).error(), TrackError::EmptyTemplate);
  EXPECT_EQ(t.init_from_template(cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)), 0.0).error(), TrackError::TemplateTooSmall);
  EXPECT_EQ(t.init_from_template(cv::Mat(20, 20, CV_8UC1, cv::Scalar(1)), 0.0).error(),
            TrackError::ZeroVarianceTemplate);

  ASSERT_TRUE(t.init(frame, scene.box_at({80, 60}), 0.0).has_value());
  EXPECT_EQ(t.update(cv::Mat(), kFrameS).error(), TrackError::EmptyFrame);
  EXPECT_EQ(t.update(scene.render({{80, 60}}, 1.0, 0.0, true), kFrameS).error(), TrackError::FrameTypeMismatch);
  EXPECT_EQ(t.update(cv::Mat(100, 160, CV_8UC1, cv::Scalar(0)), kFrameS).error(), TrackError::FrameSizeMismatch);
  EXPECT_EQ(t.update(frame, 0.0).error(), TrackError::TimeNotIncreasing);
  EXPECT_EQ(t.update(frame, std::numeric_limits<double>::infinity()).error(), TrackError::NonFiniteInput);
  t.set_scale_hint(std::numeric_limits<double>::quiet_NaN());  // ignored
  t.add_image_shift({std::numeric_limits<double>::quiet_NaN(), 0.0});  // ignored
  const auto r = t.update(frame, kFrameS);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->found);
  EXPECT_TRUE(r->kalman.x.allFinite());

  Params bad = Params::defaults();
  bad.window_sigmas = -1.0;
  Tracker invalid(bad);
  EXPECT_EQ(invalid.init(frame, scene.box_at({80, 60}), 0.0).error(), TrackError::InvalidParams);

  Tracker stored;  // a stored template bigger than the frames it then sees
  ASSERT_TRUE(stored.init_from_template(scene.render({{80, 60}}), 0.0).has_value());
  EXPECT_EQ(stored.update(cv::Mat(60, 60, CV_8UC1, cv::Scalar(3)), kFrameS).error(),
            TrackError::TemplateLargerThanFrame);
}

TEST(TrackerInput, ErrorsHaveNames) {
  EXPECT_EQ(to_string(TrackError::ZeroVarianceTemplate).substr(0, 13), "zero-variance");
  EXPECT_EQ(to_string(TrackState::Coasting), "coasting");
}

// ACQUIRING → TRACKING → COASTING → LOST → TRACKING, and the window grows while coasting.
void run_state_machine(const Params& params, const char* name) {
  SCOPED_TRACE(name);
  SyntheticScene scene(2, {200, 150}, 24);
  Tracker t(params);
  const cv::Point2d home(100, 75);
  ASSERT_TRUE(t.init(scene.render({home}), scene.box_at(home), 0.0).has_value());
  EXPECT_EQ(t.state(), TrackState::Acquiring);
  double ts = 0.0;
  auto step = [&](const SceneObject& o) {
    ts += kFrameS;
    auto r = t.update(scene.render(o), ts);
    EXPECT_TRUE(r.has_value());
    return r.value_or(TrackResult{});
  };
  auto r = step({home});
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.state, TrackState::Tracking);
  EXPECT_NEAR(r.position.x, home.x, 1.0);
  EXPECT_NEAR(r.position.y, home.y, 1.0);
  r = step({home});
  int last_area = 0;
  r = step({home, 0.0, true});  // its window comes from the corrected P, so it may be smaller than the last
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.state, TrackState::Coasting);
  bool lost = false;
  for (int i = 0; i < 200 && !lost; ++i) {
    last_area = r.search_window.area();
    r = step({home, 0.0, true});
    EXPECT_FALSE(r.found);
    lost = r.state == TrackState::Lost;
    if (!lost) {
      EXPECT_EQ(r.state, TrackState::Coasting);
      EXPECT_GE(r.search_window.area(), last_area);
    }
  }
  ASSERT_TRUE(lost);
  const cv::Point2d away(60, 50);  // re-appears elsewhere: found by the whole-frame search
  r = step({away});
  EXPECT_EQ(r.search_window, cv::Rect(0, 0, 200, 150));
  EXPECT_TRUE(r.found);
  EXPECT_EQ(r.state, TrackState::Tracking);
  EXPECT_NEAR(r.position.x, away.x, 1.5);
  EXPECT_NEAR(r.position.y, away.y, 1.5);
  r = step({away});
  EXPECT_TRUE(r.found);
  EXPECT_LT(r.search_window.area(), 200 * 150);
}

TEST(TrackerStates, PaperPreset) { run_state_machine(Params::paper(), "paper"); }
TEST(TrackerStates, DefaultPreset) { run_state_machine(Params::defaults(), "defaults"); }
TEST(TrackerStates, DefaultZnccTemplate) {
  Params p = Params::defaults();
  p.appearance = AppearanceModel::Zncc;
  run_state_machine(p, "defaults, ZNCC template");
}

// A tracker that followed the target at `home` for 5 frames, then lost it there (hidden until LOST, at most
// 200 frames): `r` is its last result, `ts` the time of its last update.
struct LostTarget {
  LostTarget(const Params& p, std::uint32_t seed, cv::Size frame, int object_px, cv::Point2d home)
      : scene(seed, frame, object_px), t(p) {
    if (!t.init(scene.render({home}), scene.box_at(home), ts).has_value()) {
      ADD_FAILURE() << "init failed";
      return;
    }
    for (int i = 0; i < 5; ++i) r = t.update(scene.render({home}), ts += kFrameS).value_or(TrackResult{});
    EXPECT_EQ(r.state, TrackState::Tracking) << "before the target was hidden";
    for (int i = 0; i < 200 && r.state != TrackState::Lost; ++i)
      r = t.update(scene.render({home, 0.0, true}), ts += kFrameS).value_or(TrackResult{});
  }
  // The next frame, the target shown at `at`.
  TrackResult show(cv::Point2d at, double angle_deg = 0.0) {
    return r = t.update(scene.render({at, angle_deg}), ts += kFrameS).value_or(TrackResult{});
  }

  SyntheticScene scene;
  Tracker t;
  double ts = 0.0;
  TrackResult r;
};

// The correlation filter's re-detection verifies the ZNCC template's whole-frame candidates: without
// them (Params::redetect_candidates_zncc) it looks only where the target was last seen, and a target
// that re-appears far from there stays lost.
TEST(TrackerStates, CorrelationFilterReAcquiresFarAwayOnlyThroughTheZnccCandidates) {
  for (const bool candidates : {true, false}) {
    SCOPED_TRACE(candidates);
    Params p = Params::defaults();
    ASSERT_EQ(p.appearance, AppearanceModel::CorrelationFilter);
    p.redetect_candidates_zncc = candidates;
    LostTarget lost(p, 2, {320, 240}, 24, {80, 70});
    ASSERT_EQ(lost.r.state, TrackState::Lost);
    const cv::Point2d away(240, 170);
    TrackResult r;
    for (int i = 0; i < 3; ++i) r = lost.show(away);
    if (candidates) {
      EXPECT_EQ(r.state, TrackState::Tracking);
      EXPECT_NEAR(r.position.x, away.x, 2.0);
      EXPECT_NEAR(r.position.y, away.y, 2.0);
    } else {
      EXPECT_EQ(r.state, TrackState::Lost);
    }
  }
}

// A selection cut from a frame the payload buffered seconds ago: the filter learnt there has no history
// to refuse its first answer, so trusted, it would lock on whatever now lies where the target was. The
// ZNCC bank acquires instead, and the target is found where it went.
TEST(TrackerStates, AnInitFrameSecondsOldIsAcquiredByTheBankNotTakenAtTheOldPlace) {
  SyntheticScene scene(5, {320, 240}, 24);
  const cv::Point2d then_at(80, 70);
  const cv::Point2d now_at(150, 120);
  Tracker t(Params::defaults());
  ASSERT_TRUE(t.init(scene.render({then_at}), scene.box_at(then_at), 0.0).has_value());
  double ts = 4.0;
  TrackResult r;
  for (int i = 0; i < 30; ++i, ts += kFrameS) {
    r = t.update(scene.render({now_at}), ts).value_or(TrackResult{});
    EXPECT_FALSE(r.found && std::hypot(r.position.x - then_at.x, r.position.y - then_at.y) < 20.0)
        << "frame " << i << ": took the old place for the target";
  }
  EXPECT_EQ(r.state, TrackState::Tracking);
  EXPECT_NEAR(r.position.x, now_at.x, 2.0);
  EXPECT_NEAR(r.position.y, now_at.y, 2.0);
}

// redetect_next(): the caller knows the target may be anywhere by now; the next update searches the whole
// frame in every preset (the correlation filter too, not only the window around the old place).
TEST(TrackerStates, RedetectNextSearchesTheWholeFrameInEveryPreset) {
  for (const Params& p : {Params::paper(), Params::defaults()}) {
    SCOPED_TRACE(p.appearance == AppearanceModel::CorrelationFilter ? "correlation filter" : "ZNCC");
    SyntheticScene scene(5, {320, 240}, 24);
    const cv::Point2d home(80, 70);
    const cv::Point2d away(240, 170);
    Tracker t(p);
    ASSERT_TRUE(t.init(scene.render({home}), scene.box_at(home), 0.0).has_value());
    double ts = 0.0;
    TrackResult r;
    for (int i = 0; i < 5; ++i) r = t.update(scene.render({home}), ts += kFrameS).value_or(TrackResult{});
    ASSERT_TRUE(r.found);
    t.redetect_next();
    r = t.update(scene.render({away}), ts += kFrameS).value_or(TrackResult{});
    EXPECT_EQ(r.search_window, cv::Rect(0, 0, 320, 240));
    EXPECT_TRUE(r.found);
    EXPECT_NEAR(r.position.x, away.x, 2.0);
    EXPECT_NEAR(r.position.y, away.y, 2.0);
  }
}

// A 12 px target in a 1280x720 frame: the whole-frame search's coarse frame is the frame itself, too much
// work for one frame with 36 copies, so each update searches a slice of them (search.cpp, kMaxCoarseWork).
// Turned 45 degrees, the target is found only by the copies near 45, which are in a later slice than the
// first: the slices must take turns for it to be re-detected at all.
TEST(TrackerStates, AWholeFrameSearchSpreadOverFramesStillFindsATurnedSmallTarget) {
  Params p = Params::defaults();
  p.appearance = AppearanceModel::Zncc;
  LostTarget lost(p, 7, {1280, 720}, 12, {200, 150});
  ASSERT_EQ(lost.r.state, TrackState::Lost);
  const cv::Point2d away(900, 500);
  TrackResult r = lost.r;
  int frames = 0;
  for (; frames < 36 && r.state != TrackState::Tracking; ++frames) r = lost.show(away, 45.0);
  ASSERT_EQ(r.state, TrackState::Tracking) << "not re-detected in " << frames << " frames";
  EXPECT_NEAR(r.position.x, away.x, 2.0);
  EXPECT_NEAR(r.position.y, away.y, 2.0);
  EXPECT_NEAR(std::remainder(r.rotation_deg - 45.0, 360.0), 0.0, 10.0);
}

// A target at (200, 90) in a 320x240 frame, and a tracker's first update on that frame when it started
// from the stored template of the target (the patch, and where it was cut when `place` is given).
struct StoredTemplateScene {
  SyntheticScene scene{3, {320, 240}, 32};
  cv::Point2d at{200, 90};
  cv::Mat first = scene.render({at});

  [[nodiscard]] cv::Mat patch() const { return first(scene.box_at(at)).clone(); }
  [[nodiscard]] TrackResult first_update(const Params& p, std::optional<cv::Point2d> place = std::nullopt) const {
    Tracker t(p);
    const auto started = place ? t.init_from_template(patch(), 0.0, *place) : t.init_from_template(patch(), 0.0);
    EXPECT_TRUE(started.has_value());
    const auto r = t.update(first, kFrameS);
    EXPECT_TRUE(r.has_value());
    return r.value_or(TrackResult{});
  }
};

TEST(TrackerStored, StoredTemplateIsFoundByWholeFrameSearch) {
  const StoredTemplateScene s;
  for (const Params& p : {Params::paper(), Params::defaults()}) {
    const auto r = s.first_update(p);
    EXPECT_TRUE(r.found);
    EXPECT_EQ(r.search_window, cv::Rect(0, 0, 320, 240));
    EXPECT_NEAR(r.position.x, s.at.x, 1.5);
    EXPECT_NEAR(r.position.y, s.at.y, 1.5);
  }
}

// The ground station's patch of a selection whose frame the payload no longer has: it says where it was,
// and the first search is a window around that place, not the whole frame.
TEST(TrackerStored, APlacedTemplateIsSearchedAroundItsPlaceFirst) {
  const StoredTemplateScene s;
  for (const Params& p : {Params::paper(), Params::defaults()}) {
    const auto r = s.first_update(p, cv::Point2d{204, 86});
    EXPECT_TRUE(r.found);
    EXPECT_NE(r.search_window, cv::Rect(0, 0, 320, 240)) << "searched the whole frame";
    EXPECT_TRUE(r.search_window.contains(cv::Point(200, 90)));
    EXPECT_NEAR(r.position.x, s.at.x, 1.5);
    EXPECT_NEAR(r.position.y, s.at.y, 1.5);
  }
  Tracker t;
  EXPECT_EQ(t.init_from_template(s.patch(), 0.0, {std::nan(""), 5}).error(), TrackError::NonFiniteInput);
}

TEST(TrackerHints, ImageShiftMovesThePrediction) {
  SyntheticScene scene(4, {320, 240}, 32);
  Params p = Params::paper();
  Tracker t(p);
  ASSERT_TRUE(t.init(scene.render({{100, 100}}), scene.box_at({100, 100}), 0.0).has_value());
  ASSERT_TRUE(t.update(scene.render({{100, 100}}), kFrameS).has_value());
  // The gimbal turns: the object jumps 40 px, far outside the settled window; the hint brings it back in.
  t.add_image_shift({40.0, 0.0});
  const auto r = t.update(scene.render({{140, 100}}), 2 * kFrameS);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->found);
  EXPECT_NEAR(r->position.x, 140.0, 1.5);
}

TEST(TrackerHints, ScaleHintSetsTheBoxSize) {
  SyntheticScene scene(5, {320, 240}, 32);
  const auto scale_after = [&](const Params& p, double hint) {
    Tracker t(p);
    EXPECT_TRUE(t.init(scene.render({{160, 120}}), scene.box_at({160, 120}), 0.0).has_value());
    if (hint > 0.0) t.set_scale_hint(hint);
    const auto r = t.update(scene.render({{160, 120}}), kFrameS);
    EXPECT_TRUE(r.has_value());
    return r ? r->scale : 0.0;
  };
  Params zncc = Params::defaults();
  zncc.appearance = AppearanceModel::Zncc;
  EXPECT_GT(scale_after(zncc, 1.2), 1.05);  // the hint, then the scale search pulls it back toward 1 at its learning rate
  // The correlation filter's scale filter measures the change from the hinted scale (the target did not
  // grow, so it measures most of the way back), but it starts from the hint.
  EXPECT_GT(scale_after(Params::defaults(), 1.2), scale_after(Params::defaults(), 0.0) + 0.01);
}

}  // namespace
}  // namespace skytrack::tracking

namespace skytrack::tracking {
namespace {

// Frames of an object gliding right at 1 px a frame; in frames [from, to) a blend of fresh noise covers
// `alpha` of its box (glare, a shadow, dust on the lens): the object is there, its score is low.
struct Degraded {
  int from;
  int to;
  double alpha;
};
std::vector<TrackResult> run_degraded(const Params& params, const Degraded& bad, int frames = 40) {
  SyntheticScene scene(8, {320, 240}, 32);
  cv::RNG rng(808);
  Tracker t(params);
  std::vector<TrackResult> out;
  auto at = [](int i) { return cv::Point2d(100.0 + i, 120.0); };
  EXPECT_TRUE(t.init(scene.render({at(0)}), scene.box_at(at(0)), 0.0).has_value());
  for (int i = 1; i < frames; ++i) {
    cv::Mat frame = scene.render({at(i)});
    if (i >= bad.from && i < bad.to) {
      const cv::Rect box = scene.box_at(at(i));
      cv::Mat noise(box.size(), CV_8UC1);
      rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
      cv::addWeighted(frame(box), 1.0 - bad.alpha, noise, bad.alpha, 0.0, frame(box));
    }
    auto r = t.update(frame, i * kFrameS);
    EXPECT_TRUE(r.has_value());
    out.push_back(r.value_or(TrackResult{}));
    if (std::getenv("SKYTRACK_TEST_VERBOSE"))
      std::cout << i << " found=" << r->found << " weak=" << r->weak << " score=" << r->score
                << " err=" << std::hypot(r->position.x - at(i).x, r->position.y - at(i).y) << "\n";
  }
  return out;
}

TEST(TrackerWeak, ALowPeakAtThePredictionIsAcceptedAsWeakAtMostConsistentMaxRunTimes) {
  Params p = Params::defaults();
  p.appearance = AppearanceModel::Zncc;  // consistent_ratio is the ZNCC template's rule
  ASSERT_GT(p.consistent_ratio, 0.0);
  const Degraded bad{20, 26, 0.45};
  const auto with = run_degraded(p, bad);
  p.consistent_ratio = 0.0;
  const auto without = run_degraded(p, bad);
  for (int i = 1; i < 40; ++i) {
    const auto& r = with[static_cast<std::size_t>(i - 1)];
    const auto& q = without[static_cast<std::size_t>(i - 1)];
    SCOPED_TRACE(i);
    if (i < bad.from) {
      EXPECT_TRUE(r.found && !r.weak);
    } else if (i < bad.from + p.consistent_max_run) {
      EXPECT_FALSE(q.found);  // the relative rule alone refuses it...
      EXPECT_TRUE(r.found);   // ...but it is where the filter expects the target
      EXPECT_TRUE(r.weak);
      EXPECT_NEAR(r.position.x, 100.0 + i, 2.0);
    } else if (i < bad.to) {
      EXPECT_FALSE(r.found);  // the run is over: coasting, as without the rule
      EXPECT_EQ(r.state, TrackState::Coasting);
    } else if (i > bad.to) {
      EXPECT_TRUE(r.found && !r.weak);
      EXPECT_NEAR(r.position.x, 100.0 + i, 1.0);
    }
  }
}

}  // namespace
}  // namespace skytrack::tracking
