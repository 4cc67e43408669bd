// The default preset's appearance model, part by part: FHOG, the correlation filter and its response
// analysis (peak, APCE, PSR), the colour model, DSST's scale filter, the patch sampler, and the whole
// model finding a moved target. Seeded random textures (cv::RNG with fixed seeds).
#include <skytrack/tracking/detail/appearance.hpp>
#include <skytrack/tracking/detail/colour_model.hpp>
#include <skytrack/tracking/detail/dcf.hpp>
#include <skytrack/tracking/detail/fhog.hpp>
#include <skytrack/tracking/detail/patch.hpp>
#include <skytrack/tracking/detail/scale_filter.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace skytrack::tracking::detail {
namespace {

cv::Mat texture(std::uint32_t seed, cv::Size size, double blur_sigma) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(), blur_sigma);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

double channel_sum(const cv::Mat& m) { return cv::sum(m)[0]; }

TEST(Fhog, AVerticalEdgeVotesForTheHorizontalGradientOnlyAndAFlatPatchForNothing) {
  cv::Mat grey(32, 40, CV_8U, cv::Scalar(40));
  grey.colRange(20, 40).setTo(200);  // dark | bright: gradient +x, orientation 0 (contrast-sensitive bin 0)
  Fhog fhog;
  FeatureMaps out;
  fhog.compute(grey, 4, out);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(kFhogChannels));
  EXPECT_EQ(out.front().size(), cv::Size(10, 8));
  double others = 0.0;
  for (int o = 1; o < 18; ++o) others += channel_sum(out[static_cast<std::size_t>(o)]);
  EXPECT_GT(channel_sum(out[0]), 1.0);
  EXPECT_LT(others, 1e-6);
  EXPECT_GT(channel_sum(out[18]), 1.0);  // the insensitive bin of 0°
  for (const cv::Mat& m : out) {
    double lo = 0.0;
    double hi = 0.0;
    cv::minMaxLoc(m, &lo, &hi);
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 0.5 * 4 * 0.2 + 1e-6);  // 4 truncated normalisations × 0.5
  }
  // Bright | dark: the gradient points the other way, bin 9 (180°); the insensitive bin stays 18.
  cv::Mat flipped;
  cv::flip(grey, flipped, 1);
  fhog.compute(flipped, 4, out);
  EXPECT_GT(channel_sum(out[9]), 1.0);
  EXPECT_LT(channel_sum(out[0]), 1e-6);
  EXPECT_GT(channel_sum(out[18]), 1.0);
  fhog.compute(cv::Mat(32, 40, CV_8U, cv::Scalar(90)), 4, out);
  for (const cv::Mat& m : out) EXPECT_EQ(cv::countNonZero(m), 0);
}

FeatureMaps random_maps(std::uint32_t seed, cv::Size grid, int channels) {
  FeatureMaps x;
  for (int c = 0; c < channels; ++c) {
    cv::Mat m;
    texture(seed + static_cast<std::uint32_t>(c), grid, 1.0).convertTo(m, CV_32F, 1.0 / 255.0);
    x.push_back(m);
  }
  return x;
}

FeatureMaps shifted(const FeatureMaps& x, int dx, int dy) {
  FeatureMaps out;
  for (const cv::Mat& m : x) {
    cv::Mat s(m.size(), m.type());
    for (int y = 0; y < m.rows; ++y)
      for (int c = 0; c < m.cols; ++c)
        s.at<float>((y + dy + m.rows) % m.rows, (c + dx + m.cols) % m.cols) = m.at<float>(y, c);
    out.push_back(s);
  }
  return out;
}

// Odd and even grid sides: both layouts of OpenCV's packed spectra (the filter's energy term).
class CorrelationFilterGrid : public ::testing::TestWithParam<cv::Size> {};

TEST_P(CorrelationFilterGrid, FindsTheShiftOfItsTrainingSampleAndAnswersItselfWithTheLabelPeak) {
  const cv::Size grid = GetParam();
  CorrelationFilter f;
  f.configure(grid, 1.0, 1e-4);
  cv::Mat response;
  f.respond(random_maps(1, grid, 3), response);
  EXPECT_EQ(cv::countNonZero(response), 0);  // untrained: zeros
  const FeatureMaps x = random_maps(1, grid, 3);
  f.train(x, 1.0);
  ASSERT_TRUE(f.trained());
  f.respond(x, response);
  ResponsePeak p = analyse_response(response);
  EXPECT_NEAR(p.shift_cells.x, 0.0, 0.05);
  EXPECT_NEAR(p.shift_cells.y, 0.0, 0.05);
  // Nearly unregularised, the filter answers its own sample with the label (peak 1); a wrong energy
  // term B (the denominator) would not.
  EXPECT_NEAR(p.peak, 1.0, 0.05);
  for (const auto& [dx, dy] : {std::pair{3, -2}, std::pair{-4, 5}}) {
    f.respond(shifted(x, dx, dy), response);
    p = analyse_response(response);
    EXPECT_NEAR(p.shift_cells.x, dx, 0.3) << dx << "," << dy;
    EXPECT_NEAR(p.shift_cells.y, dy, 0.3) << dx << "," << dy;
    EXPECT_GT(p.peak, 0.3);
  }
  // An unrelated sample: no clear peak.
  f.respond(random_maps(50, grid, 3), response);
  EXPECT_LT(analyse_response(response).peak, 0.5);
}

INSTANTIATE_TEST_SUITE_P(OddAndEven, CorrelationFilterGrid,
                         ::testing::Values(cv::Size(24, 20), cv::Size(25, 21), cv::Size(24, 21)));

TEST(CorrelationFilter, ALearningRateMixesTheOldModelWithTheNewSample) {
  const cv::Size grid(20, 16);
  const FeatureMaps a = random_maps(3, grid, 2);
  const FeatureMaps b = random_maps(30, grid, 2);
  CorrelationFilter slow;
  CorrelationFilter fast;
  for (CorrelationFilter* f : {&slow, &fast}) {
    f->configure(grid, 1.0, 1e-3);
    f->train(a, 1.0);
  }
  slow.train(b, 0.01);
  fast.train(b, 0.9);
  cv::Mat r;
  slow.respond(a, r);
  const double slow_a = analyse_response(r).peak;
  fast.respond(a, r);
  const double fast_a = analyse_response(r).peak;
  EXPECT_GT(slow_a, fast_a + 0.2);  // the slow learner still knows a; the fast one has moved on to b
}

TEST(ResponsePeak, ApceAndPsrOfAKnownMap) {
  cv::Mat r(10, 10, CV_32F, cv::Scalar(0.0F));
  r.at<float>(0, 0) = 1.0F;  // the peak at shift (0, 0)
  r.at<float>(0, 1) = 0.5F;  // a right neighbour: the vertex moves right
  r.at<float>(5, 5) = -0.2F;
  const ResponsePeak p = analyse_response(r);
  EXPECT_DOUBLE_EQ(p.peak, 1.0);
  // Parabola through (−1, 0), (0, 1), (1, 0.5): vertex at 0.5·(0 − 0.5)/(0 − 2 + 0.5) = 1/6.
  EXPECT_NEAR(p.shift_cells.x, 1.0 / 6.0, 1e-9);
  EXPECT_NEAR(p.shift_cells.y, 0.0, 1e-9);
  // APCE = |1 − (−0.2)|² / mean((F + 0.2)²) over 100 cells.
  const double energy = (1.2 * 1.2 + 0.7 * 0.7 + 0.0 + 97 * 0.04) / 100.0;
  EXPECT_NEAR(p.apce, 1.44 / energy, 1e-4);
  // PSR: the sidelobe is every cell more than 2 from the peak (cyclically): 75 cells, one of them −0.2.
  const double mean = -0.2 / 75.0;
  const double sd = std::sqrt(0.04 / 75.0 - mean * mean);
  EXPECT_NEAR(p.psr, (1.0 - mean) / sd, 1e-3);
  // A negative shift: the peak two cells up and left.
  cv::Mat q(10, 10, CV_32F, cv::Scalar(0.0F));
  q.at<float>(8, 8) = 1.0F;
  EXPECT_NEAR(analyse_response(q).shift_cells.x, -2.0, 1e-9);
  EXPECT_NEAR(analyse_response(q).shift_cells.y, -2.0, 1e-9);
}

TEST(ColourModel, TheTargetsColourIsLikelyAndTheBackgroundsIsNot) {
  cv::Mat patch(60, 80, CV_8UC3, cv::Scalar(40, 160, 40));           // green grass
  const cv::Rect target(28, 20, 24, 24);  // 6x6 cells of 4 px, centred on the patch
  patch(target).setTo(cv::Scalar(30, 30, 220));                        // a red car
  ColourModel m;
  m.configure(32, 3);
  cv::Mat like;
  m.likelihood(patch, like);
  EXPECT_EQ(cv::countNonZero(like), 0);
  m.train(patch, target, {31, 23, 18, 18}, 1.0);
  m.likelihood(patch, like);
  EXPECT_GT(like.at<float>(30, 40), 0.99F);
  EXPECT_LT(like.at<float>(5, 5), 0.01F);
  // Cell means of 4 px cells; the colour response peaks at the target's shift.
  cv::Mat cells;
  cv::resize(like, cells, {20, 15}, 0, 0, cv::INTER_AREA);
  cv::Mat integral;
  cv::Mat response;
  colour_response(cells, {6.0, 6.0}, integral, response);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(response, nullptr, &best, nullptr, &at);
  EXPECT_EQ(at, cv::Point(0, 0));
  EXPECT_GT(best, 0.95);
  // Moved 3 cells right in the patch: the response peaks at shift (3, 0).
  cv::Mat moved(60, 80, CV_8UC3, cv::Scalar(40, 160, 40));
  moved(target + cv::Point(12, 0)).setTo(cv::Scalar(30, 30, 220));
  m.likelihood(moved, like);
  cv::resize(like, cells, {20, 15}, 0, 0, cv::INTER_AREA);
  colour_response(cells, {6.0, 6.0}, integral, response);
  cv::minMaxLoc(response, nullptr, &best, nullptr, &at);
  EXPECT_EQ(at, cv::Point(3, 0));
}

TEST(CropResized, UnitScaleCopiesTheRegionAndOutsideTheFrameReplicatesTheBorder) {
  const cv::Mat image = texture(7, {64, 48}, 1.0);
  cv::Mat out;
  cv::Mat scratch;
  crop_resized(image, {30.0, 20.0}, {16.0, 12.0}, {16, 12}, out, scratch);  // pixel i covers [i, i+1)
  EXPECT_LE(cv::norm(out, image(cv::Rect(22, 14, 16, 12)), cv::NORM_INF), 1.0);
  crop_resized(image, {0.0, 0.0}, {8.0, 8.0}, {8, 8}, out, scratch);
  EXPECT_EQ(out.at<std::uint8_t>(0, 0), image.at<std::uint8_t>(0, 0));
  // Shrinking by 4 averages whole pixels.
  crop_resized(image, {32.0, 24.0}, {64.0, 48.0}, {16, 12}, out, scratch);
  cv::Mat area;
  cv::resize(image, area, {16, 12}, 0, 0, cv::INTER_AREA);
  EXPECT_LE(cv::norm(out, area, cv::NORM_INF), 1.0);
}

// A structured target (blobs, a rim, a dark disc: what FHOG sees at 4-px cells) drawn `zoom` times its
// size at the centre of a textured frame.
cv::Mat zoomed_scene(double zoom) {
  cv::Mat frame = texture(11, {320, 240}, 4.0) / 2 + 60;
  cv::Mat target = texture(12, {40, 30}, 4.0);
  cv::rectangle(target, cv::Rect(0, 0, 40, 30), cv::Scalar(255), 2);
  cv::circle(target, {14, 12}, 5, cv::Scalar(0), cv::FILLED);
  cv::Mat big;
  cv::resize(target, big, {}, zoom, zoom, cv::INTER_LINEAR);
  big.copyTo(frame(cv::Rect(160 - big.cols / 2, 120 - big.rows / 2, big.cols, big.rows)));
  return frame;
}

// As in tracking: the target grows (or shrinks) 1.5 % a frame for 15 frames; each frame the filter
// estimates the change and learns at the new scale (DSST's rate). It follows to within 5 % (the
// synthetic target's features move in 4-px cell steps, so the estimate moves in steps too).
TEST(ScaleFilter, FollowsATargetThatGrowsOrShrinksFrameByFrame) {
  for (const double growth : {1.015, 1.0 / 1.015}) {
    SCOPED_TRACE(growth);
    ScaleFilter s;
    ScaleFilterConfig c;
    c.scales = 33;
    s.configure(c, {40, 30});
    EXPECT_DOUBLE_EQ(s.estimate(zoomed_scene(1.0), {160, 120}, 1.0), 1.0);  // untrained
    s.train(zoomed_scene(1.0), {160, 120}, 1.0, 1.0);
    EXPECT_NEAR(s.estimate(zoomed_scene(1.0), {160, 120}, 1.0), 1.0, 0.01);
    double scale = 1.0;
    double zoom = 1.0;
    for (int i = 0; i < 15; ++i) {
      zoom *= growth;
      const cv::Mat frame = zoomed_scene(zoom);
      scale *= s.estimate(frame, {160, 120}, scale);
      s.train(frame, {160, 120}, scale, 0.025);
    }
    EXPECT_NEAR(scale / zoom, 1.0, 0.05) << "scale " << scale << ", zoom " << zoom;
  }
}

TEST(Appearance, FindsTheTargetMovedWithinThePatchInColourAndGrey) {
  for (const bool colour : {false, true}) {
    SCOPED_TRACE(colour);
    cv::Mat grey = texture(21, {320, 240}, 3.0) / 2 + 60;
    const cv::Mat target = texture(22, {30, 24}, 1.0);
    cv::Mat moved = grey.clone();
    target.copyTo(grey(cv::Rect(145, 108, 30, 24)));   // centre (160, 120)
    target.copyTo(moved(cv::Rect(152, 103, 30, 24)));  // centre (167, 115)
    cv::Mat frame = grey;
    cv::Mat frame2 = moved;
    if (colour) {
      cv::cvtColor(grey, frame, cv::COLOR_GRAY2BGR);
      cv::cvtColor(moved, frame2, cv::COLOR_GRAY2BGR);
    }
    Appearance a;
    a.init(frame, grey, {160, 120}, {30, 24}, 1.0, AppearanceConfig{});
    ASSERT_TRUE(a.ready());
    const Located same = a.locate(frame, {160, 120}, 1.0);
    EXPECT_NEAR(same.centre.x, 160.0, 1.0);
    EXPECT_NEAR(same.centre.y, 120.0, 1.0);
    const Located l = a.locate(frame2, {160, 120}, 1.0);
    EXPECT_NEAR(l.centre.x, 167.0, 1.5);
    EXPECT_NEAR(l.centre.y, 115.0, 1.5);
    EXPECT_GT(l.response.peak, 0.5 * same.response.peak);
    EXPECT_GT(a.search_radius_px(1.0), 10.0);
    // The target gone (flat ground where it was): a much weaker, flatter answer.
    cv::Mat gone = texture(21, {320, 240}, 3.0) / 2 + 60;
    if (colour) cv::cvtColor(gone, gone, cv::COLOR_GRAY2BGR);
    const Located g = a.locate(gone, {160, 120}, 1.0);
    EXPECT_LT(g.response.peak, 0.7 * l.response.peak);
    EXPECT_LT(g.response.apce, l.response.apce);
  }
}

}  // namespace
}  // namespace skytrack::tracking::detail
