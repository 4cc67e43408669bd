// ZNCC kernel (eq. 1) against a brute-force reference, peaks, and the rotation bank (eq. 2–3).
#include <skytrack/tracking/detail/matching.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>

namespace skytrack::tracking::detail {
namespace {

// Eq. 1 written out, in double precision.
double zncc_at(const cv::Mat& f, const cv::Mat& t, int u, int v) {
  double fm = 0.0;
  double tm = 0.0;
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x) {
      fm += f.at<std::uint8_t>(v + y, u + x);
      tm += t.at<std::uint8_t>(y, x);
    }
  fm /= static_cast<double>(t.total());
  tm /= static_cast<double>(t.total());
  double num = 0.0;
  double ff = 0.0;
  double tt = 0.0;
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x) {
      const double a = f.at<std::uint8_t>(v + y, u + x) - fm;
      const double b = t.at<std::uint8_t>(y, x) - tm;
      num += a * b;
      ff += a * a;
      tt += b * b;
    }
  return num / std::sqrt(ff * tt);
}

// An 8-bit image of `size`, each pixel uniform in [0, 255].
cv::Mat random_image(cv::RNG& rng, cv::Size size) {
  cv::Mat m(size, CV_8UC1);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(Zncc, MatchesBruteForceOnRandomImages) {
  const std::uint32_t seed = 20261214;
  std::cout << "seed=" << seed << "\n";
  cv::RNG rng(seed);
  for (const auto& [image_size, templ_size] : {std::pair{cv::Size(40, 30), cv::Size(7, 5)},
                                              std::pair{cv::Size(64, 48), cv::Size(22, 36)},
                                              std::pair{cv::Size(33, 57), cv::Size(16, 16)}}) {
    const cv::Mat image = random_image(rng, image_size);
    const cv::Mat templ = random_image(rng, templ_size);
    cv::Mat result;
    zncc_map(image, templ, result);
    ASSERT_EQ(result.size(), image_size - templ_size + cv::Size(1, 1));
    double worst = 0.0;
    for (int v = 0; v < result.rows; ++v)
      for (int u = 0; u < result.cols; ++u)
        worst = std::max(worst, std::abs(result.at<float>(v, u) - zncc_at(image, templ, u, v)));
    EXPECT_LT(worst, 1e-4) << image_size << " " << templ_size;
  }
}

TEST(Zncc, WritesIntoAPreallocatedBufferInPlace) {
  cv::RNG rng(7);
  cv::Mat image = random_image(rng, {50, 50});
  const cv::Mat templ = image(cv::Rect(10, 12, 9, 9)).clone();
  cv::Mat buffer(100, 100, CV_32FC1, cv::Scalar(0));
  cv::Mat view = buffer(cv::Rect(0, 0, 42, 42));
  const auto* before = view.data;
  zncc_map(image, templ, view);
  EXPECT_EQ(view.data, before);
  EXPECT_NEAR(buffer.at<float>(12, 10), 1.0f, 1e-5);
}

TEST(ZnccBlocks, IsTheMeanOfEachBlocksZnccAndOneBlockIsPlainZncc) {  // through BlockZncc
  const std::uint32_t seed = 20261215;
  std::cout << "seed=" << seed << "\n";
  cv::RNG rng(seed);
  cv::Mat image = random_image(rng, {56, 48});
  cv::Mat templ = random_image(rng, {17, 21});  // odd sides: blocks of unequal size
  cv::Mat plain;
  cv::Mat one;
  zncc_map(image, templ, plain);
  zncc_map_blocks(image, templ, 1, one);
  EXPECT_LT(cv::norm(plain, one, cv::NORM_INF), 1e-4);
  for (const int n : {2, 3}) {
    cv::Mat blocks;
    zncc_map_blocks(image, templ, n, blocks);
    ASSERT_EQ(blocks.size(), plain.size());
    double worst = 0.0;
    for (int v = 0; v < blocks.rows; ++v)
      for (int u = 0; u < blocks.cols; ++u) {
        double mean = 0.0;
        for (int by = 0; by < n; ++by)
          for (int bx = 0; bx < n; ++bx) {
            const int x0 = templ.cols * bx / n;
            const int y0 = templ.rows * by / n;
            const cv::Rect b(x0, y0, templ.cols * (bx + 1) / n - x0, templ.rows * (by + 1) / n - y0);
            mean += zncc_at(image(cv::Rect(x0, y0, image.cols - x0, image.rows - y0)), templ(b), u, v);
          }
        worst = std::max(worst, std::abs(blocks.at<float>(v, u) - mean / (n * n)));
      }
    EXPECT_LT(worst, 1e-4) << n << "x" << n;
  }
}

// One BlockZncc over many windows and two templates, sizes changing in between: every map is the one a
// fresh computation gives (the cached spectra follow the template versions and the sizes).
TEST(ZnccBlocks, ReuseAcrossWindowsTemplatesAndSizesGivesFreshResults) {
  cv::RNG rng(5);
  BlockZncc z;
  for (const auto& [wsize, tsize] : {std::pair{cv::Size(60, 50), cv::Size(20, 14)},
                                     std::pair{cv::Size(60, 50), cv::Size(20, 14)},
                                     std::pair{cv::Size(71, 45), cv::Size(20, 14)},
                                     std::pair{cv::Size(71, 45), cv::Size(13, 22)}}) {
    const cv::Mat t0 = random_image(rng, tsize);
    const cv::Mat t1 = random_image(rng, tsize);
    static std::uint64_t version = 0;
    z.configure(wsize, tsize, 2);
    z.set_template(0, t0, ++version);
    z.set_template(1, t1, ++version);
    for (int w = 0; w < 3; ++w) {
      const cv::Mat window = random_image(rng, wsize);
      z.set_window(window);
      for (const auto& [slot, t] : {std::pair{0, &t0}, std::pair{1, &t1}}) {
        cv::Mat reused;
        cv::Mat fresh;
        z.map(slot, reused);
        zncc_map_blocks(window, *t, 2, fresh);
        EXPECT_LT(cv::norm(reused, fresh, cv::NORM_INF), 1e-5) << wsize << " " << tsize << " slot " << slot;
      }
    }
  }
}

// The whole-frame search: 36 templates (slots) over one window, each map the plain ZNCC of its own
// template (cv::matchTemplate's), a flat stretch of the window scoring 0 as there.
TEST(ZnccBlocks, ThirtySixSlotsOverOneWindowEachGiveTheirOwnTemplatesZncc) {
  cv::RNG rng(36);
  cv::Mat window = random_image(rng, {120, 90});
  window(cv::Rect(0, 0, 40, 30)).setTo(128);
  std::vector<cv::Mat> bank(36);
  BlockZncc z;
  z.configure(window.size(), {12, 12}, 1, 36);
  for (int i = 0; i < 36; ++i) {
    bank[static_cast<std::size_t>(i)].create(12, 12, CV_8UC1);
    rng.fill(bank[static_cast<std::size_t>(i)], cv::RNG::UNIFORM, 0, 256);
    z.set_template(i, bank[static_cast<std::size_t>(i)], 1);
  }
  z.set_window(window);
  for (int i = 0; i < 36; ++i) {
    cv::Mat shared;
    cv::Mat plain;
    z.map(i, shared);
    zncc_map(window, bank[static_cast<std::size_t>(i)], plain);
    EXPECT_LT(cv::norm(shared, plain, cv::NORM_INF), 1e-4) << "slot " << i;
    EXPECT_EQ(shared.at<float>(5, 5), 0.0F) << "slot " << i << ": a flat stretch of the window scores 0";
  }
}

// A shadow over half the target (its left half at 35 % brightness): each 2x2 block is an affine copy
// of the template's, so block ZNCC stays at 1, where the whole-template ZNCC falls.
TEST(ZnccBlocks, AShadowOverHalfTheTargetLeavesTheBlockScoreAtOne) {
  cv::RNG rng(11);
  cv::Mat image(60, 60, CV_8UC1);
  rng.fill(image, cv::RNG::UNIFORM, 40, 220);
  const cv::Rect box(20, 16, 24, 20);
  const cv::Mat templ = image(box).clone();
  cv::Mat shadowed = image.clone();
  cv::Mat left = shadowed(cv::Rect(box.x, box.y, box.width / 2, box.height));
  left.convertTo(left, CV_8U, 0.35, 0.0);
  cv::Mat whole;
  cv::Mat blocks;
  zncc_map(shadowed, templ, whole);
  zncc_map_blocks(shadowed, templ, 2, blocks);
  const double at_whole = whole.at<float>(box.y, box.x);
  const double at_blocks = blocks.at<float>(box.y, box.x);
  std::cout << "at the target: whole-template ZNCC " << at_whole << ", 2x2 block ZNCC " << at_blocks << "\n";
  EXPECT_GT(at_blocks, 0.999);
  EXPECT_LT(at_whole, 0.9);
  const Peak peak = find_peak(blocks, false, false);
  EXPECT_EQ(peak.location, cv::Point2d(box.x, box.y));
}

TEST(Zncc, SameSizeIsOneForAnAffineBrightnessChangeAndZeroForFlat) {
  cv::RNG rng(3);
  cv::Mat a(20, 30, CV_8UC1);
  rng.fill(a, cv::RNG::UNIFORM, 50, 150);
  cv::Mat b;
  a.convertTo(b, CV_8U, 1.5, 10.0);
  EXPECT_NEAR(zncc_same_size(a, b), 1.0, 1e-3);
  EXPECT_DOUBLE_EQ(zncc_same_size(a, cv::Mat(20, 30, CV_8UC1, cv::Scalar(9))), 0.0);
}

TEST(Peak, SubpixelFitFindsAParabolaVertex) {
  cv::Mat map(9, 9, CV_32FC1);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x)
      map.at<float>(y, x) = static_cast<float>(1.0 - 0.01 * ((x - 4.3) * (x - 4.3) + (y - 3.8) * (y - 3.8)));
  const Peak p = find_peak(map, true, true);
  EXPECT_NEAR(p.location.x, 4.3, 1e-3);
  EXPECT_NEAR(p.location.y, 3.8, 1e-3);
  EXPECT_GT(p.sharpness, 1.0);
}

TEST(Peak, IgnoresNaN) {
  cv::Mat map(3, 3, CV_32FC1, cv::Scalar(0.2));
  map.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  map.at<float>(2, 1) = 0.5f;
  const Peak p = find_peak(map, true, false);
  EXPECT_DOUBLE_EQ(p.score, 0.5);
  EXPECT_EQ(p.location, cv::Point2d(1, 2));
}

// A scene turned about the target: the copy at that angle wins. The paper's copies (zero corners) are
// tested with an object on black ground, where their black corners are right; context copies on texture.
TEST(RotationBank, RotatedTargetIsFoundAtTheRightAngle) {
  cv::RNG rng(11);
  cv::Mat texture(200, 200, CV_32F);
  rng.fill(texture, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(texture, texture, cv::Size(), 2.0);
  cv::normalize(texture, texture, 0, 255, cv::NORM_MINMAX);
  texture.convertTo(texture, CV_8U);
  cv::Mat object_on_black(200, 200, CV_8U, cv::Scalar(0));
  cv::Mat disc(200, 200, CV_8U, cv::Scalar(0));
  cv::circle(disc, {100, 100}, 11, cv::Scalar(255), cv::FILLED);
  texture.copyTo(object_on_black, disc);
  const cv::Point2d c(100.0, 100.0);
  for (const bool context : {false, true}) {
    const cv::Mat& scene = context ? texture : object_on_black;
    const cv::Mat templ = scene(cv::Rect(82, 88, 36, 24)).clone();  // centred on c (continuous coordinates)
    const auto bank = context ? rotated_copies_context(scene, c, 1.0, templ.size(), 36)
                              : rotated_copies_zero_corners(templ, 36);
    ASSERT_EQ(bank.size(), 36u);
    for (const double turn : {30.0, 130.0, 250.0}) {
      cv::Mat turned;
      cv::warpAffine(scene, turned, cv::getRotationMatrix2D(cv::Point2f(99.5f, 99.5f), turn, 1.0), scene.size());
      // Searched the way the tracker does, in a window around the target (±12 px).
      const cv::Rect window(70, 76, 60, 48);
      int best = -1;
      double best_score = -2.0;
      cv::Point2d best_at;
      for (int i = 0; i < 36; ++i) {
        cv::Mat result;
        zncc_map(turned(window), bank[static_cast<std::size_t>(i)], result);
        const Peak p = find_peak(result, true, false);
        if (p.score > best_score) {
          best_score = p.score;
          best = i;
          best_at = p.location + cv::Point2d(window.x + 18.0, window.y + 12.0);
        }
      }
      EXPECT_EQ(best * 10, static_cast<int>(turn)) << "context=" << context;
      EXPECT_NEAR(best_at.x, c.x, 1.0);
      EXPECT_NEAR(best_at.y, c.y, 1.0);
      EXPECT_GT(best_score, 0.95);
    }
  }
}

// The paper's copies have black corners: halfway between copies (5°) they score clearly lower than
// context copies do.
TEST(RotationBank, ZeroCornersAreBlackAndContextCopiesAreFilled) {
  cv::Mat templ(24, 36, CV_8UC1, cv::Scalar(200));
  const auto bank = rotated_copies_zero_corners(templ, 36);
  EXPECT_EQ(bank[0].at<std::uint8_t>(0, 0), 200);
  EXPECT_EQ(bank[9].at<std::uint8_t>(0, 0), 0);  // 90°: the corner maps from outside the patch
  cv::Mat frame(100, 100, CV_8UC1, cv::Scalar(200));
  const auto ctx = rotated_copies_context(frame, {50.0, 50.0}, 1.0, templ.size(), 36);
  EXPECT_EQ(ctx[9].at<std::uint8_t>(0, 0), 200);
}

TEST(ModelMapping, SampleAtUnitScaleCopiesTheBox) {
  cv::RNG rng(5);
  cv::Mat frame = random_image(rng, {80, 60});
  cv::Mat out;
  sample(frame, {30.0 + 5.0, 20.0 + 4.0}, 0.0, 1.0, {10, 8}, out);  // box (30, 20, 10, 8)
  EXPECT_EQ(cv::norm(out, frame(cv::Rect(30, 20, 10, 8)), cv::NORM_INF), 0.0);
  const cv::Point2d p = to_frame({10.0, 10.0}, 90.0, 2.0, {1.0, 0.0});  // right in the model → up on screen
  EXPECT_NEAR(p.x, 10.0, 1e-12);
  EXPECT_NEAR(p.y, 8.0, 1e-12);
}

}  // namespace
}  // namespace skytrack::tracking::detail
