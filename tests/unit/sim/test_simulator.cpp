// Simulator: determinism, ground truth against the pixels, centring angles, pointing, occluder, decoys.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <skytrack/sim/simulator.hpp>

#include "lab.hpp"

namespace {

using skytrack::sim::GimbalAngles;
using skytrack::sim::SimConfig;
using skytrack::sim::Simulator;
namespace lab = skytrack::sim::testing;

SimConfig small_default() {
  SimConfig c = skytrack::sim::default_sim_config();
  c.ground.procedural_size_px = 1024;  // 102 m square, tiled: quicker to generate in tests
  return c;
}

TEST(Simulator, SameSeedAndPointingsGiveTheSameFrames) {
  SimConfig c = small_default();
  c.effects.vibration.random_bursts_per_min = 20;
  c.effects.drop_probability = 0.1;
  c.seed = 7;
  std::cout << "seed=" << c.seed << "\n";
  auto a = Simulator::create(c);
  auto b = Simulator::create(c);
  ASSERT_TRUE(a && b);
  for (std::uint64_t n : {0U, 1U, 17U, 90U, 301U}) {
    const GimbalAngles p{0.01 * static_cast<double>(n % 7), -0.02};
    const auto ra = a->render(n, static_cast<double>(n) / 30.0, p);
    const auto rb = b->render(n, static_cast<double>(n) / 30.0, p);
    ASSERT_EQ(ra.truth.dropped, rb.truth.dropped);
    if (ra.truth.dropped) continue;
    ASSERT_EQ(cv::norm(ra.image, rb.image, cv::NORM_INF), 0.0) << "frame " << n;
    EXPECT_EQ(ra.truth.target_centre_px, rb.truth.target_centre_px);
  }
  c.seed = 8;
  auto other = Simulator::create(c);
  ASSERT_TRUE(other);
  EXPECT_GT(cv::norm(a->render(1, 1 / 30.0, {}).image, other->render(1, 1 / 30.0, {}).image, cv::NORM_L1),
            0.0);
}

TEST(Simulator, TargetIsDrawnWhereTheTruthSays) {
  skytrack::test::TempDir dir;
  auto sim = Simulator::create(lab::lab_config(dir));
  ASSERT_TRUE(sim) << sim.error().message();
  for (double t : {0.0, 2.5, 6.0, 11.0, 17.5}) {
    // Half the frames centred on the target, half with a fixed pointing the target stays in view of.
    const GimbalAngles p = t < 5 ? sim->centring_angles(t) : sim->centring_angles(t + 0.6);
    const auto r = sim->render(0, t, p);
    ASSERT_TRUE(r.truth.in_view && r.truth.visible) << "t=" << t;
    const cv::Mat any = lab::non_grey_mask(r.image);
    const cv::Rect drawn = cv::boundingRect(any);
    const cv::Rect2d box = r.truth.target_box_px;
    // Everything drawn lies inside the truth box (1.5 px for the anti-aliased edge), and fills it.
    EXPECT_GE(drawn.x, box.x - 1.5) << "t=" << t;
    EXPECT_GE(drawn.y, box.y - 1.5) << "t=" << t;
    EXPECT_LE(drawn.br().x, box.br().x + 1.5) << "t=" << t;
    EXPECT_LE(drawn.br().y, box.br().y + 1.5) << "t=" << t;
    EXPECT_GT(drawn.area(), 0.8 * box.area()) << "t=" << t;
    // The centre lies mid-box, and every target-coloured pixel lies in the box.
    const cv::Point2d c = r.truth.target_centre_px;
    EXPECT_NEAR(c.x, box.x + box.width / 2, 0.6);
    EXPECT_NEAR(c.y, box.y + box.height / 2, 0.6);
    const cv::Mat green = lab::green_mask(r.image);
    const cv::Rect grown = cv::Rect{cv::Point(cvFloor(box.x) - 2, cvFloor(box.y) - 2),
                                    cv::Point(cvCeil(box.br().x) + 2, cvCeil(box.br().y) + 2)} &
                           cv::Rect{0, 0, 640, 480};
    // As many green pixels as the patch covers: 4.5 x 1.8 m less the notch; a ground area A seen near
    // the image centre with the optical axis at angle theta from vertical covers A f^2 cos^3(theta) / h^2.
    const double f = sim->focal_length_px();
    const double cos_theta = std::cos(p.pan_rad) * std::cos(p.tilt_rad);
    const double patch_px =
        4.5 * 1.8 * (1.0 - 80.0 / 1440.0) * f * f * std::pow(cos_theta, 3) / (120.0 * 120.0);
    EXPECT_NEAR(cv::countNonZero(green), patch_px, 0.15 * patch_px) << "t=" << t;
    EXPECT_EQ(cv::countNonZero(green(grown)), cv::countNonZero(green)) << "green outside the box, t=" << t;
  }
}

TEST(Simulator, ProceduralCarStandsOutInsideItsBox) {
  auto sim = Simulator::create(small_default());
  ASSERT_TRUE(sim);
  for (double t : {0.0, 4.0, 9.0}) {
    const auto r = sim->render(0, t, sim->centring_angles(t));
    const cv::Rect box = cv::Rect(r.truth.target_box_px) & cv::Rect{0, 0, 640, 480};
    cv::Mat bgr[3];
    cv::split(r.image, bgr);
    const cv::Mat red = (bgr[2] > bgr[1] + 60) & (bgr[2] > bgr[0] + 60);
    const double inside = cv::countNonZero(red(box)) / static_cast<double>(box.area());
    cv::Mat ring = cv::Mat::zeros(r.image.size(), CV_8U);
    cv::rectangle(ring, cv::Rect{box.x - 15, box.y - 15, box.width + 30, box.height + 30}, 255, -1);
    ring(box).setTo(0);
    const double outside = cv::countNonZero(red & ring) / static_cast<double>(cv::countNonZero(ring));
    EXPECT_GT(inside, 0.2) << "t=" << t;  // a turned car fills less of its axis-aligned box
    EXPECT_LT(outside, 0.03) << "t=" << t;
  }
}

TEST(Simulator, CentringAnglesPutTheTargetAtTheImageCentre) {
  skytrack::test::TempDir dir;
  SimConfig c = lab::lab_config(dir);
  c.aircraft.vx_mps = 3.0;  // also with a drifting aircraft
  c.aircraft.y_m = 10.0;
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  for (int i = 0; i < 12; ++i) {
    const double t = i * sim->loop_period_s() / 12.0;
    const auto truth = sim->truth(0, t, sim->centring_angles(t));
    EXPECT_NEAR(truth.target_centre_px.x, 320.0, 1e-6) << "t=" << t;
    EXPECT_NEAR(truth.target_centre_px.y, 240.0, 1e-6) << "t=" << t;
    EXPECT_NEAR(truth.centring.pan_rad, truth.gimbal.pan_rad, 1e-12);
    // From the pixels: the patch's outline box is centred within a couple of pixels.
    const auto r = sim->render(0, t, truth.centring);
    const cv::Rect drawn = cv::boundingRect(lab::non_grey_mask(r.image));
    // (At oblique headings the notch cuts one extreme corner: the outline's box shifts by up to ~3 px.)
    EXPECT_NEAR(drawn.x + drawn.width / 2.0, 320.0, 3.5) << "t=" << t;
    EXPECT_NEAR(drawn.y + drawn.height / 2.0, 240.0, 3.5) << "t=" << t;
    EXPECT_NEAR(lab::centroid(lab::non_grey_mask(r.image)).x, 320.0, 3.5) << "t=" << t;
    EXPECT_NEAR(lab::centroid(lab::non_grey_mask(r.image)).y, 240.0, 3.5) << "t=" << t;
  }
}

TEST(Simulator, PanRightMovesTheSceneLeftAndTiltUpMovesItDown) {
  auto sim = Simulator::create(small_default());
  ASSERT_TRUE(sim);
  const GimbalAngles c = sim->centring_angles(3.0);
  const double f = sim->focal_length_px();
  const auto right = sim->truth(0, 3.0, {c.pan_rad + 0.02, c.tilt_rad});
  const auto up = sim->truth(0, 3.0, {c.pan_rad, c.tilt_rad + 0.02});
  EXPECT_NEAR(right.target_centre_px.x, 320.0 - f * std::tan(0.02), 1.5);
  EXPECT_NEAR(right.target_centre_px.y, 240.0, 1.5);
  EXPECT_NEAR(up.target_centre_px.y, 240.0 + f * std::tan(0.02), 1.5);
  EXPECT_NEAR(up.target_centre_px.x, 320.0, 1.5);
}

TEST(Simulator, TargetTurnsWithThePath) {
  skytrack::test::TempDir dir;
  auto sim = Simulator::create(lab::lab_config(dir));
  ASSERT_TRUE(sim);
  // Clockwise ellipse from the bottom: heading -x (pi) at t = 0, then up (-y), i.e. -pi/2 a quarter on.
  const auto start = sim->truth(0, 0.0, sim->centring_angles(0.0));
  EXPECT_NEAR(std::abs(start.target_heading_rad), M_PI, 0.05);
  EXPECT_GT(start.target_box_px.width, 2 * start.target_box_px.height);
  double t_quarter = 0;
  for (double t = 0; t < sim->loop_period_s(); t += 0.05) {
    if (std::abs(sim->truth(0, t, {}).target_heading_rad + M_PI / 2) < 0.02) {
      t_quarter = t;
      break;
    }
  }
  ASSERT_GT(t_quarter, 0);
  const auto quarter = sim->truth(0, t_quarter, sim->centring_angles(t_quarter));
  EXPECT_GT(quarter.target_box_px.height, 2 * quarter.target_box_px.width);
  EXPECT_LT(quarter.target_ground_m.x, -35.0);  // on the ellipse's left side
  // Speed changes along the loop (speed_variation 0.3 around 8 m/s).
  double lo = 1e9, hi = 0;
  for (double t = 0; t < sim->loop_period_s(); t += 0.25) {
    lo = std::min(lo, sim->truth(0, t, {}).target_speed_mps);
    hi = std::max(hi, sim->truth(0, t, {}).target_speed_mps);
  }
  EXPECT_LT(lo, 6.0);
  EXPECT_GT(hi, 10.0);
}

TEST(Simulator, OccluderHidesTheTargetDuringItsWindowOnly) {
  skytrack::test::TempDir dir;
  SimConfig c = lab::lab_config(dir);
  c.effects.occluders = {{.window = {.start_s = 2.0, .duration_s = 2.0}, .radius_m = 4.0}};
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  for (double t : {1.0, 1.99, 2.0, 3.0, 3.99, 4.0, 5.0}) {
    const auto r = sim->render(0, t, sim->centring_angles(t));
    const bool inside = t >= 2.0 && t < 4.0;
    EXPECT_EQ(r.truth.occluded, inside) << "t=" << t;
    EXPECT_EQ(r.truth.visible, !inside) << "t=" << t;
    const int green = cv::countNonZero(lab::green_mask(r.image));
    if (inside) {
      EXPECT_EQ(green, 0) << "t=" << t;
    } else {
      EXPECT_GT(green, 400) << "t=" << t;
    }
  }
}

TEST(Simulator, DecoysAreDrawnWhereTheTruthSays) {
  skytrack::test::TempDir dir;
  SimConfig c = lab::lab_config(dir);
  c.decoys.resize(2);
  c.decoys[0].y_m = 20.0;  // parked across the road from the path
  c.decoys[0].heading_deg = 90;
  c.decoys[1].follow_path = true;  // driving the path 3 s behind the target
  c.decoys[1].lag_s = 3.0;
  for (auto& d : c.decoys) d.tint_bgr = {1.0, 0.6, 1.0};
  auto sim = Simulator::create(c);
  ASSERT_TRUE(sim);
  const auto r = sim->render(0, 4.0, {0.0, -std::atan(15.0 / 120.0)});  // look 15 m south of nadir
  ASSERT_EQ(r.truth.decoy_centres_px.size(), 2U);
  for (const auto& d : r.truth.decoy_centres_px) {
    ASSERT_TRUE(cv::Rect(0, 0, 640, 480).contains(d));
    // A tinted (darker green) decoy pixel at its centre; not the target's exact colour.
    const cv::Vec3b px = r.image.at<cv::Vec3b>(cv::Point(d));
    EXPECT_NEAR(px[1], 220 * 0.6, 6);
    EXPECT_NEAR(px[0], 40, 6);
  }
  EXPECT_GT(cv::norm(r.truth.decoy_centres_px[1] - r.truth.target_centre_px), 50.0);
}

}  // namespace

namespace {

TEST(Simulator, DefaultTargetStartsInTheNadirViewAndLaterLeavesIt) {
  // Autonomous mode searches the first frames with the gimbal at zero: the target must be there; and
  // the loop must matter: later the target drives out of a camera that does not follow it.
  auto sim = Simulator::create(small_default());
  ASSERT_TRUE(sim);
  EXPECT_TRUE(sim->truth(0, 0.0, {}).in_view);
  bool left = false;
  double max_pan = 0, max_tilt = 0;
  for (double t = 0; t < sim->loop_period_s(); t += 0.1) {
    left = left || !sim->truth(0, t, {}).in_view;
    max_pan = std::max(max_pan, std::abs(sim->centring_angles(t).pan_rad));
    max_tilt = std::max(max_tilt, std::abs(sim->centring_angles(t).tilt_rad));
  }
  EXPECT_TRUE(left);
  EXPECT_LT(max_pan, 25.0 * M_PI / 180);  // inside the paper's +-30 deg gimbal
  EXPECT_LT(max_tilt, 25.0 * M_PI / 180);
}

}  // namespace
