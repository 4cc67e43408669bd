// sim: camera: ids, capture times and pacing against a FakeClock, the pointing it asks for, ground
// truth per frame, dropped frames, and a closed loop steered from the truth.
#include <gtest/gtest.h>

#include <fstream>
#include <skytrack/camera/camera.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/test/paths.hpp>
#include <thread>
#include <vector>

namespace skytrack::camera {
namespace {

using namespace std::chrono_literals;

// A world file with a smaller procedural map (quicker to generate) and the given extra YAML.
std::string world(const skytrack::test::TempDir& dir, const std::string& extra = "") {
  const auto path = dir / "world.yaml";
  std::ofstream{path} << "ground: {procedural_size_px: 1024}\n" << extra;
  return "sim:" + path.string();
}

TEST(SimCamera, FastPacingGivesEveryFrameWithNominalTimes) {
  skytrack::test::TempDir dir;
  FakeClock clock;
  const auto t0 = clock.now();
  std::vector<skytrack::MonoTime> asked;
  std::vector<std::uint64_t> truth_ids;
  CameraOptions o;
  o.pacing = Pacing::fast;
  o.on_sim_truth = [&](std::uint64_t id, const skytrack::sim::GroundTruth& t) {
    truth_ids.push_back(id);
    EXPECT_NEAR(t.time_s, static_cast<double>(id - 1) / 30.0, 1e-9);
  };
  auto cam = open_camera(world(dir), o, clock, [&](skytrack::MonoTime t) {
    asked.push_back(t);
    return Pointing{};
  });
  ASSERT_TRUE(cam) << cam.error().message();
  const auto info = (*cam)->info();
  EXPECT_EQ(info.width_px, 640);
  EXPECT_EQ(info.height_px, 480);
  EXPECT_DOUBLE_EQ(info.fps, 30.0);
  EXPECT_DOUBLE_EQ(info.hfov_deg, 30.0);
  for (std::uint64_t i = 1; i <= 5; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->id, i);
    EXPECT_EQ(f->capture_time - t0, std::chrono::duration_cast<skytrack::MonoTime::duration>(
                                        std::chrono::duration<double>(static_cast<double>(i - 1) / 30.0)));
    EXPECT_EQ(f->image.type(), CV_8UC3);
    EXPECT_EQ(f->image.size(), cv::Size(640, 480));
    ASSERT_EQ(asked.size(), i);
    EXPECT_EQ(asked.back(), f->capture_time);  // the pointing is asked at the frame's own time
  }
  EXPECT_EQ(truth_ids, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
}

TEST(SimCamera, RealtimePacingFollowsTheInjectedClock) {
  skytrack::test::TempDir dir;
  FakeClock clock;
  CameraOptions o;
  o.pacing = Pacing::realtime;
  o.timeout_ms = 100;
  auto cam = open_camera(world(dir), o, clock);
  ASSERT_TRUE(cam) << cam.error().message();
  const auto first = (*cam)->read();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->id, 1U);
  // The clock stands still: the next frame never becomes due, so read() gives up (bounded).
  const auto stuck = (*cam)->read();
  ASSERT_FALSE(stuck);
  EXPECT_EQ(stuck.error().code, CameraErrc::timeout);
  // 5 frame periods later the frame due now is delivered; the ones in between are skipped.
  clock.advance(std::chrono::microseconds{166'667});
  const auto late = (*cam)->read();
  ASSERT_TRUE(late) << late.error().message();
  EXPECT_EQ(late->id, 6U);
  // A reader waiting for a frame is released when another thread moves the clock.
  std::thread stepper{[&] {
    std::this_thread::sleep_for(20ms);
    clock.advance(40ms);
  }};
  const auto next = (*cam)->read();
  stepper.join();
  ASSERT_TRUE(next) << next.error().message();
  EXPECT_EQ(next->id, 7U);
}

TEST(SimCamera, DroppedFramesLeaveIdGaps) {
  skytrack::test::TempDir dir;
  FakeClock clock;
  CameraOptions o;
  o.pacing = Pacing::fast;
  int dropped = 0;
  o.on_sim_truth = [&](std::uint64_t, const skytrack::sim::GroundTruth& t) { dropped += t.dropped ? 1 : 0; };
  auto cam = open_camera(world(dir, "seed: 5\neffects: {drop_probability: 0.3, noise_sigma: 0}\n"), o, clock);
  ASSERT_TRUE(cam) << cam.error().message();
  std::uint64_t last = 0;
  int gaps = 0;
  for (int i = 0; i < 60; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f);
    ASSERT_GT(f->id, last);
    gaps += static_cast<int>(f->id - last - 1);
    last = f->id;
  }
  EXPECT_GT(gaps, 10);
  EXPECT_EQ(gaps, dropped);
}

TEST(SimCamera, ClosedLoopFromTheTruthKeepsTheTargetCentred) {
  // Steering with the previous frame's centring angles: the target's image-plane error is at most
  // what it moves in one frame (<= ~12 m/s / 30 fps / 0.1 m per px = 4 px).
  skytrack::test::TempDir dir;
  FakeClock clock;
  Pointing next{};
  double worst_px = 0;
  CameraOptions o;
  o.pacing = Pacing::fast;
  o.on_sim_truth = [&](std::uint64_t id, const skytrack::sim::GroundTruth& t) {
    if (id > 1) worst_px = std::max(worst_px, cv::norm(t.target_centre_px - cv::Point2d{320, 240}));
    next = {t.centring.pan_rad, t.centring.tilt_rad};
  };
  auto cam = open_camera(world(dir, "effects: {noise_sigma: 0}\n"), o, clock,
                         [&](skytrack::MonoTime) { return next; });
  ASSERT_TRUE(cam);
  for (int i = 0; i < 90; ++i) ASSERT_TRUE((*cam)->read());
  EXPECT_GT(worst_px, 0.5);  // the target does move between frames
  EXPECT_LT(worst_px, 5.0);
}

TEST(SimCamera, SeedOptionAndGreyFrames) {
  skytrack::test::TempDir dir;
  FakeClock clock;
  CameraOptions o;
  o.pacing = Pacing::fast;
  auto a = open_camera(world(dir) + "?seed=3&grey=1", o, clock);
  auto b = open_camera(world(dir) + "?seed=4&grey=1", o, clock);
  ASSERT_TRUE(a && b);
  const auto fa = (*a)->read();
  const auto fb = (*b)->read();
  ASSERT_TRUE(fa && fb);
  EXPECT_EQ(fa->image.type(), CV_8UC1);
  EXPECT_GT(cv::norm(fa->image, fb->image, cv::NORM_L1), 0.0);
}

TEST(SimCamera, MissingOrBadConfigIsAClearError) {
  skytrack::test::TempDir dir;
  FakeClock clock;
  const auto missing = open_camera("sim:/nonexistent/world.yaml", {}, clock);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, CameraErrc::missing_source);
  EXPECT_NE(missing.error().message().find("/nonexistent/world.yaml"), std::string::npos);
  const auto bad = open_camera(world(dir, "camera: {hfov_deg: 500}\n"), {}, clock);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, CameraErrc::sim_config);
  EXPECT_NE(bad.error().message().find("camera.hfov_deg"), std::string::npos) << bad.error().message();
}

}  // namespace
}  // namespace skytrack::camera
