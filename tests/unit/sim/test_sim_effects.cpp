// Effects: dropped frames, vibration blur, noise, illumination drift; ground maps from files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <skytrack/sim/simulator.hpp>

#include <filesystem>
#include <fstream>
#include <skytrack/test/paths.hpp>

#include "lab.hpp"

namespace {

using skytrack::sim::SimConfig;
using skytrack::sim::Simulator;
namespace lab = skytrack::sim::testing;

double sharpness(const cv::Mat& bgr) {
  cv::Mat grey, lap;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, lap, CV_32F);
  return cv::mean(cv::abs(lap))[0];
}

SimConfig quiet_default() {
  SimConfig c = skytrack::sim::default_sim_config();
  c.ground.procedural_size_px = 1024;
  c.effects.noise_sigma = 0;
  c.effects.illumination.gain_amplitude = 0;
  return c;
}

TEST(SimEffects, DropsTheConfiguredShareOfFramesDeterministically) {
  SimConfig c = quiet_default();
  c.effects.drop_probability = 0.25;
  c.seed = 99;
  std::cout << "seed=" << c.seed << "\n";
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  int dropped = 0;
  for (std::uint64_t n = 0; n < 2000; ++n)
    dropped += sim->truth(n, static_cast<double>(n) / 30, {}).dropped ? 1 : 0;
  EXPECT_NEAR(dropped / 2000.0, 0.25, 0.04);
  std::uint64_t first = 0;
  while (!sim->truth(first, 0, {}).dropped) ++first;
  const auto r = sim->render(first, static_cast<double>(first) / 30, {});
  EXPECT_TRUE(r.truth.dropped);
  EXPECT_TRUE(r.image.empty());
}

TEST(SimEffects, VibrationBurstBlursOnlyInsideItsWindow) {
  SimConfig c = quiet_default();
  c.effects.vibration.bursts = {{.start_s = 1.0, .duration_s = 0.5}};
  c.effects.vibration.kernel_length_px = 15;
  auto sim = Simulator::create(c);
  SimConfig calm = quiet_default();
  auto still = Simulator::create(calm);
  ASSERT_TRUE(sim && still);
  for (double t : {0.9, 1.2, 1.6}) {
    const auto p = still->centring_angles(t);
    const auto r = sim->render(30, t, p);
    const auto s = still->render(30, t, p);
    const bool burst = t >= 1.0 && t < 1.5;
    EXPECT_EQ(r.truth.blurred, burst) << "t=" << t;
    if (burst) {
      EXPECT_LT(sharpness(r.image), 0.6 * sharpness(s.image)) << "t=" << t;
    } else {
      EXPECT_EQ(cv::norm(r.image, s.image, cv::NORM_INF), 0.0) << "t=" << t;
    }
  }
}

TEST(SimEffects, RandomBurstsComeAtTheConfiguredRate) {
  SimConfig c = quiet_default();
  c.effects.vibration.random_bursts_per_min = 6;
  c.effects.vibration.random_burst_duration_s = 1.0;
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  int blurred = 0;
  const int frames = 30 * 600;  // 10 minutes at 30 fps: 60 bursts of 1 s = 10 % of the frames
  for (int n = 0; n < frames; n += 3) blurred += sim->truth(0, n / 30.0, {}).blurred ? 1 : 0;
  EXPECT_NEAR(blurred / (frames / 3.0), 0.10, 0.01);
}

TEST(SimEffects, NoiseHasTheConfiguredSigma) {
  skytrack::test::TempDir dir;
  SimConfig c = lab::lab_config(dir);
  c.effects.noise_sigma = 5.0;
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  const auto r = sim->render(3, 0.1, {0.3, 0.3});  // looking away from the target: only grey ground
  cv::Scalar mean, sd;
  cv::meanStdDev(r.image.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 5.0, 0.3);
  EXPECT_NEAR(mean[0], lab::kGrey, 0.5);
  EXPECT_GT(cv::norm(r.image, sim->render(4, 0.1, {0.3, 0.3}).image, cv::NORM_L1), 0.0)
      << "noise must change per frame";
}

TEST(SimEffects, IlluminationDriftsSlowly) {
  skytrack::test::TempDir dir;
  SimConfig c = lab::lab_config(dir);
  c.effects.illumination.gain_amplitude = 0.2;
  c.effects.illumination.period_s = 40;
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  const auto at_peak = sim->render(0, 10.0, {0.3, 0.3});  // sin(pi/2): gain 1.2
  EXPECT_NEAR(at_peak.truth.illumination_gain, 1.2, 1e-9);
  EXPECT_NEAR(cv::mean(at_peak.image)[0], lab::kGrey * 1.2, 1.0);
  const auto at_trough = sim->render(0, 30.0, {0.3, 0.3});
  EXPECT_NEAR(cv::mean(at_trough.image)[0], lab::kGrey * 0.8, 1.0);
}

TEST(SimEffects, AerialStillIsTiledBeyondItsEdge) {
  SKYTRACK_REQUIRE_DATA(aero, "images/aero1.jpg");
  SimConfig c = quiet_default();
  c.ground.image = aero.string();
  c.ground.metres_per_pixel = 0.1;  // 64 x 48 m: the camera's ~64 m wide view sees its edges
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim) << sim.error().message();
  EXPECT_EQ(sim->ground_map().cols, 640);
  const auto r = sim->render(0, 0, {0.25, 0.0});  // 30 m east: beyond the map's edge at 32 m
  cv::Scalar mean, sd;
  cv::meanStdDev(r.image, mean, sd);
  EXPECT_GT(sd[0], 10.0) << "the view beyond the edge must still be textured";
}

// A ground or target picture is checked from its header before it is decoded: a few bytes claiming
// 30000 x 30000 px (2.7 GB in BGR) are refused naming the limit.
TEST(SimEffects, AGroundOrTargetPictureOverTheLimitIsRefusedFromItsHeader) {
  skytrack::test::TempDir dir;
  std::string png{"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\x75\x30\0\0\x75\x30\x08\x02\0\0\0\0\0\0\0", 33};
  std::ofstream{dir / "huge.png", std::ios::binary} << png;
  SimConfig c = quiet_default();
  c.ground.image = (dir / "huge.png").string();
  auto sim = Simulator::create(c);
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error().code, skytrack::sim::SimErrc::unreadable_ground_image);
  EXPECT_NE(sim.error().message().find("huge.png: 30000 x 30000 px (PNG header): more than the limit of 8192 x 8192 px"),
            std::string::npos)
      << sim.error().message();
  c = quiet_default();
  c.target.image = (dir / "huge.png").string();
  sim = Simulator::create(c);
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error().code, skytrack::sim::SimErrc::unreadable_target_image);
  EXPECT_NE(sim.error().message().find("more than the limit of 2048 x 2048 px"), std::string::npos)
      << sim.error().message();
}

TEST(SimEffects, UnreadableImagesAreErrorsNamingTheFile) {
  SimConfig c = quiet_default();
  c.ground.image = "/nonexistent/map.jpg";
  auto sim = Simulator::create(c);
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error().code, skytrack::sim::SimErrc::unreadable_ground_image);
  EXPECT_NE(sim.error().message().find("/nonexistent/map.jpg"), std::string::npos);
  c = quiet_default();
  c.target.image = "/nonexistent/car.png";
  sim = Simulator::create(c);
  ASSERT_FALSE(sim);
  EXPECT_EQ(sim.error().code, skytrack::sim::SimErrc::unreadable_target_image);
  c = quiet_default();
  c.camera.fps = 0;
  sim = Simulator::create(c);
  ASSERT_FALSE(sim);
  EXPECT_NE(sim.error().message().find("camera.fps"), std::string::npos);
}

TEST(SimEffects, SnapshotTemplateIsTheTargetAsSeen) {
  const SimConfig c = quiet_default();
  const cv::Mat tpl = skytrack::sim::snapshot_template(c, 0.0, 0);
  ASSERT_FALSE(tpl.empty());
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  const auto truth = sim->truth(0, 0.0, sim->centring_angles(0.0));
  EXPECT_NEAR(tpl.cols, truth.target_box_px.width, 2.0);
  EXPECT_NEAR(tpl.rows, truth.target_box_px.height, 2.0);
  // It matches the rendered (noisy) frame at the truth position with a high ZNCC score.
  SimConfig noisy = c;
  noisy.effects.noise_sigma = 2.0;
  auto live = Simulator::create(noisy);
  ASSERT_TRUE(live);
  const double t = 0.0;  // later the car has turned: the tracker's rotation bank handles that
  const auto r = live->render(15, t, live->centring_angles(t));
  cv::Mat score;
  cv::matchTemplate(r.image, tpl, score, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  EXPECT_GT(best, 0.9);
  EXPECT_NEAR(at.x + tpl.cols / 2.0, r.truth.target_centre_px.x, 3.0);
  EXPECT_NEAR(at.y + tpl.rows / 2.0, r.truth.target_centre_px.y, 3.0);
}

}  // namespace

namespace {

TEST(SimTruthCsv, LineHasAValuePerHeaderColumn) {
  auto sim = Simulator::create(quiet_default());
  ASSERT_TRUE(sim);
  const auto truth = sim->truth(41, 41 / 30.0, {0.01, 0.02});
  const std::string header = skytrack::sim::TruthCsv::header();
  const std::string line = skytrack::sim::TruthCsv::line(42, truth);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(line.begin(), line.end(), ','));
  EXPECT_EQ(line.rfind("42,41,", 0), 0U) << line;
}

}  // namespace
