#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <skytrack/payload/frame_ring.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

cv::Mat textured(int w, int h, int seed) {
  cv::Mat m(h, w, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

TEST(FrameRing, KeepsTheNewestAndFindsById) {
  FrameRing ring{3};
  const MonoTime t0{};
  for (std::uint64_t id = 10; id < 15; ++id) {
    ring.push({id, t0 + std::chrono::milliseconds{id}, textured(8, 8, static_cast<int>(id)), 0, 0});
  }
  EXPECT_EQ(ring.size(), 3U);
  EXPECT_FALSE(ring.find(11).has_value());
  ASSERT_TRUE(ring.find(12).has_value());
  EXPECT_EQ(ring.find(12)->id, 12U);
  EXPECT_EQ(ring.newest()->id, 14U);
}

TEST(FrameRing, SelectionIsCutFromTheFrameTheOperatorSaw) {
  FrameRing ring{10};
  const MonoTime t0{std::chrono::seconds{100}};
  const cv::Mat old_frame = textured(640, 480, 1);
  ring.push({7, t0, old_frame, 0, 0});
  ring.push({8, t0 + 33ms, textured(640, 480, 2), 0, 0});
  const auto cut = cut_selection(ring, 7, {100, 120, 40, 30}, t0 + 1s, {640, 480}, {0, 0}, SelectionRules{});
  ASSERT_TRUE(cut.has_value()) << to_string(cut.error());
  EXPECT_EQ(cut->box, cv::Rect(100, 120, 40, 30));
  EXPECT_EQ(cv::norm(cut->patch, old_frame(cv::Rect(100, 120, 40, 30)), cv::NORM_INF), 0.0);
  EXPECT_NEAR(cut->age_s, 1.0, 1e-9);
}

TEST(FrameRing, SearchWindowGrowsWithAgeAndFollowsTheImageShift) {
  FrameRing ring{4};
  const MonoTime t0{std::chrono::seconds{100}};
  ring.push({1, t0, textured(640, 480, 3), 0, 0});
  SelectionRules rules;
  rules.min_window_px = 10;
  rules.max_target_speed_px_s = 50;
  const auto fresh = cut_selection(ring, 1, {300, 200, 20, 20}, t0, {640, 480}, {0, 0}, rules);
  const auto aged = cut_selection(ring, 1, {300, 200, 20, 20}, t0 + 2s, {640, 480}, {0, 0}, rules);
  ASSERT_TRUE(fresh && aged);
  EXPECT_EQ(fresh->search_window, cv::Rect(290, 190, 40, 40));
  EXPECT_EQ(aged->search_window, cv::Rect(190, 90, 240, 240));  // +100 px each side after 2 s
  const auto shifted = cut_selection(ring, 1, {300, 200, 20, 20}, t0, {640, 480}, {-50, 30}, rules);
  ASSERT_TRUE(shifted);
  EXPECT_EQ(shifted->search_window, cv::Rect(240, 220, 40, 40));
}

TEST(FrameRing, BadSelectionsAreNamed) {
  FrameRing ring{4};
  const MonoTime t0{};
  cv::Mat frame = textured(640, 480, 4);
  frame(cv::Rect(0, 0, 100, 100)).setTo(128);  // a flat corner
  ring.push({5, t0, frame, 0, 0});
  const SelectionRules r;
  const cv::Size size{640, 480};
  EXPECT_EQ(cut_selection(ring, 99, {10, 10, 20, 20}, t0, size, {}, r).error(), SelectionError::unknown_frame);
  EXPECT_EQ(cut_selection(ring, 5, {700, 10, 20, 20}, t0, size, {}, r).error(), SelectionError::outside_frame);
  EXPECT_EQ(cut_selection(ring, 5, {630, 10, 40, 20}, t0, size, {}, r).error(), SelectionError::outside_frame);
  EXPECT_EQ(cut_selection(ring, 5, {300, 10, 4, 20}, t0, size, {}, r).error(), SelectionError::too_small);
  EXPECT_EQ(cut_selection(ring, 5, {0, 0, 560, 420}, t0, size, {}, r).error(), SelectionError::too_large);
  EXPECT_EQ(cut_selection(ring, 5, {10, 10, 40, 40}, t0, size, {}, r).error(), SelectionError::zero_variance);
  EXPECT_EQ(cut_selection(ring, 5, {300, 10, -4, 20}, t0, size, {}, r).error(), SelectionError::outside_frame);
}

TEST(FrameRing, CheckTemplateOnUploadedPatches) {
  const SelectionRules r;
  EXPECT_EQ(check_template(cv::Mat(32, 32, CV_8UC1, cv::Scalar(7)), {640, 480}, r), SelectionError::zero_variance);
  EXPECT_EQ(check_template(textured(600, 300, 5), {640, 480}, r), SelectionError::too_large);
  EXPECT_EQ(check_template(cv::Mat{}, {640, 480}, r), SelectionError::too_small);
  EXPECT_FALSE(check_template(textured(32, 32, 6), {640, 480}, r).has_value());
}

}  // namespace
}  // namespace skytrack::payload
