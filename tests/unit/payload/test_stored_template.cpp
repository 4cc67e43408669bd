// load_stored_template(): mode.template is checked from its header before it is decoded.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include <skytrack/payload/stored_template.hpp>
#include <skytrack/test/image_forgery.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::payload {
namespace {

void write(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream{path, std::ios::binary}.write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
}

TEST(StoredTemplate, ARealImageWithinTheLimitLoads) {
  test::TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "t.png").string(), cv::Mat(40, 60, CV_8UC4, cv::Scalar(1, 2, 3, 255))));
  const auto t = load_stored_template(dir / "t.png");
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->size(), cv::Size(60, 40));
  EXPECT_EQ(t->channels(), 3);  // alpha dropped
}

TEST(StoredTemplate, A16000PxPngIsRefusedFromItsHeaderNamingTheLimit) {
  test::TempDir dir;
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(16, 16, CV_8UC1, cv::Scalar(7)), png));
  write(dir / "big.png", test::png_claiming(png, 16000, 16000));
  const auto t = load_stored_template(dir / "big.png");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), "mode.template: " + (dir / "big.png").string() +
                           ": 16000 x 16000 px (PNG header): more than the limit of 512 x 512 px, 196608 pixels");
}

TEST(StoredTemplate, MissingAndNonImageFilesAreNamed) {
  test::TempDir dir;
  EXPECT_EQ(load_stored_template(dir / "none.png").error(), "mode.template: " + (dir / "none.png").string() + ": no such file");
  std::ofstream{dir / "t.txt"} << "not an image\n";
  EXPECT_EQ(load_stored_template(dir / "t.txt").error(),
            "mode.template: " + (dir / "t.txt").string() + ": not a PNG, JPEG, Netpbm (PGM/PPM) or BMP image");
}

}  // namespace
}  // namespace skytrack::payload
