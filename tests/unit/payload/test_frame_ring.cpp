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

FrameRingLimits generous() { return FrameRingLimits{30.0, 1.0, std::size_t{1} << 30}; }

TEST(FrameRing, KeepsEveryFrameForRecentSecondsAndFindsById) {
  FrameRing ring{FrameRingLimits{30.0, 0.1, std::size_t{1} << 30}};
  const MonoTime t0{std::chrono::seconds{100}};
  for (std::uint64_t id = 10; id < 20; ++id) {  // 30 fps
    ring.push({id, t0 + std::chrono::milliseconds{33 * (id - 10)}, textured(8, 8, static_cast<int>(id)), 0, 0});
  }
  EXPECT_EQ(ring.size(), 4U);  // within 0.1 s of the newest (297 ms): 198, 231, 264, 297
  EXPECT_FALSE(ring.find(15).has_value());
  ASSERT_TRUE(ring.find(16).has_value());
  EXPECT_EQ(ring.find(16)->id, 16U);
  EXPECT_EQ(ring.newest()->id, 19U);
}

TEST(FrameRing, FramesSentToTheGroundAreKeptKeepSeconds) {
  FrameRing ring{FrameRingLimits{12.0, 1.0, std::size_t{1} << 30}};
  const MonoTime t0{std::chrono::seconds{100}};
  std::uint64_t id = 0;
  for (int ms = 0; ms <= 20000; ms += 33, ++id) {  // 20 s at 30 fps, one frame a second sent down
    ring.push({id, t0 + std::chrono::milliseconds{ms}, textured(8, 8, 1), 0, 0});
    if (id % 30 == 0) ring.mark_sampled(id);
  }
  // The last second of frames, plus the sampled ones of the last 12 s.
  EXPECT_TRUE(ring.find(id - 1).has_value());
  EXPECT_FALSE(ring.find(id - 40).has_value()) << "an unsampled frame older than recent_s";
  const std::uint64_t sampled_10s_ago = (id - 300) / 30 * 30;
  EXPECT_TRUE(ring.find(sampled_10s_ago).has_value()) << "a sampled frame 10 s old";
  EXPECT_FALSE(ring.find(30).has_value()) << "a sampled frame 19 s old";
  EXPECT_LT(ring.size(), 30U + 14U);
}

TEST(FrameRing, NothingGrowsPastTheByteBoundWhateverTheTimes) {
  const std::size_t frame_bytes = 1024 * 768 * 3;  // 2.25 MiB, BGR
  FrameRingLimits limits{3600.0, 3600.0, 10 * frame_bytes + frame_bytes / 2};
  FrameRing ring{limits};
  const MonoTime t0{};
  for (std::uint64_t id = 0; id < 100; ++id) {
    ring.push({id, t0 + std::chrono::milliseconds{33 * id}, cv::Mat(768, 1024, CV_8UC3, cv::Scalar(1, 2, 3)), 0, 0,
               id % 2 == 0});
    ASSERT_LE(ring.bytes(), limits.max_bytes) << "after frame " << id;
  }
  EXPECT_EQ(ring.size(), 10U);
  EXPECT_LE(ring.high_water_bytes(), limits.max_bytes);
  EXPECT_EQ(ring.newest()->id, 99U);
  EXPECT_FALSE(ring.find(89).has_value()) << "oldest first, sampled or not";

  FrameRing tiny{FrameRingLimits{30, 1, frame_bytes - 1}};
  tiny.push({1, t0, cv::Mat(768, 1024, CV_8UC3), 0, 0});
  EXPECT_EQ(tiny.size(), 0U);
  EXPECT_EQ(tiny.too_large(), 1U);
}

TEST(FrameRing, ACameraWhoseOneFrameDoesNotFitIsRefusedNamingTheLimit) {
  const FrameRingLimits limits{30, 1, std::size_t{64} << 20};
  EXPECT_FALSE(ring_refusal(limits, 640, 480).has_value());
  const auto why = ring_refusal(limits, 8192, 8192);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("frame_buffer.max_mib"), std::string::npos) << *why;
  EXPECT_NE(why->find("64 MiB"), std::string::npos) << *why;
  EXPECT_NE(why->find("8192x8192"), std::string::npos) << *why;
  EXPECT_NE(why->find("192 MiB"), std::string::npos) << *why;
}

TEST(FrameHistory, RemembersWhenAndFromWhereLongAfterTheImageIsGone) {
  FrameHistory h;
  const MonoTime t0{};
  constexpr std::uint64_t n = FrameHistory::kMaxEntries + 10;
  for (std::uint64_t id = 5; id < 5 + 2 * n; id += 2) {
    h.push({id, t0 + std::chrono::milliseconds{id}, 0.001 * static_cast<double>(id), 0});
  }
  EXPECT_EQ(h.size(), FrameHistory::kMaxEntries);
  const std::uint64_t last = 5 + 2 * (n - 1);
  ASSERT_TRUE(h.find(last).has_value());
  EXPECT_DOUBLE_EQ(h.find(last)->pan_rad, 0.001 * static_cast<double>(last));
  EXPECT_FALSE(h.find(last - 1).has_value()) << "a gap (a dropped frame)";
  EXPECT_FALSE(h.find(5).has_value()) << "beyond the bound";
  h.push({3, t0, 0, 0});  // the camera started counting again
  EXPECT_EQ(h.size(), 1U);
  EXPECT_TRUE(h.find(3).has_value());
}

TEST(FrameRing, SelectionIsCutFromTheFrameTheOperatorSaw) {
  FrameRing ring{generous()};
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
  FrameRing ring{generous()};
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
  FrameRing ring{generous()};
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
