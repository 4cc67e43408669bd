// Sizes the ground station takes from outside, checked from the image header before anything decodes
// them (issue 11 item 5): a received (or replayed: `replay` feeds the same GroundStation) JPEG frame, and
// a template file for upload.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/mission/runner.hpp"
#include "skytrack/test/image_forgery.hpp"
#include "skytrack/test/paths.hpp"
#include "skytrack/transfer/frame_transfer.hpp"

namespace skytrack::gcs {
namespace {

constexpr std::uint8_t kCamera = std::to_underlying(protocol::MavComponent::CAMERA);

std::vector<std::uint8_t> small_jpeg() {
  std::vector<std::uint8_t> jpeg;
  EXPECT_TRUE(cv::imencode(".jpg", cv::Mat(24, 32, CV_8UC3, cv::Scalar(10, 20, 30)), jpeg));
  return jpeg;
}

class ReceivedFrames : public ::testing::Test {
 protected:
  ReceivedFrames() {
    gs.set_on_frame([this](const ReceivedFrame& f) { shown.push_back(f.header.frame_id); });
  }
  void receive(std::uint32_t frame_id, const std::vector<std::uint8_t>& jpeg) {
    for (const auto& chunk : transfer::chunk_frame({frame_id, 0, 32, 24}, jpeg)) gs.on_message(chunk, 1, kCamera);
  }
  FakeClock clock;
  GcsConfig config;
  GroundStation gs{config, clock};
  std::vector<std::uint32_t> shown;
};

TEST_F(ReceivedFrames, AJpegWithinTheLimitIsShown) {
  receive(1, small_jpeg());
  EXPECT_EQ(shown, std::vector<std::uint32_t>{1});
  EXPECT_EQ(gs.view().link.images_refused, 0U);
}

TEST_F(ReceivedFrames, ASmallJpegClaiming30000PxIsRefusedBeforeDecodingAndLogged) {
  const auto forged = test::jpeg_claiming(small_jpeg(), 30000, 30000);
  ASSERT_LT(forged.size(), 1000U);  // the was 396 bytes
  receive(1, forged);
  receive(2, std::vector<std::uint8_t>{'G', 'I', 'F', '8', '9', 'a', 0, 0});
  EXPECT_TRUE(shown.empty());
  EXPECT_EQ(gs.view().link.images_refused, 2U);
  EXPECT_FALSE(gs.latest_frame().has_value());
  bool logged = false;
  for (const auto& e : gs.view().events) {
    logged = logged || e.find("frame 1 refused (1 so far): 30000 x 30000 px (JPEG header): more than the limit of "
                              "4096 x 4096 px, 12582912 pixels") != std::string::npos;
  }
  EXPECT_TRUE(logged);
  receive(3, small_jpeg());  // the link goes on
  EXPECT_EQ(shown, std::vector<std::uint32_t>{3});
}

TEST(TemplateFile, A16000PxPngIsRefusedFromItsHeaderNamingTheLimit) {
  test::TempDir dir;
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(16, 16, CV_8UC1, cv::Scalar(7)), png));
  const auto forged = test::png_claiming(png, 16000, 16000);
  std::ofstream{dir / "big.png", std::ios::binary}.write(reinterpret_cast<const char*>(forged.data()),
                                                         static_cast<std::streamsize>(forged.size()));
  const auto t = load_template_image(dir / "big.png");
  ASSERT_FALSE(t);
  EXPECT_EQ(t.error(), (dir / "big.png").string() +
                           ": 16000 x 16000 px (PNG header): more than the limit of 512 x 512 px, 196608 pixels");
  ASSERT_TRUE(cv::imwrite((dir / "ok.png").string(), cv::Mat(20, 30, CV_8UC1, cv::Scalar(9))));
  const auto ok = load_template_image(dir / "ok.png");
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_EQ(ok->width, 30);
  EXPECT_EQ(ok->height, 20);
}

}  // namespace
}  // namespace skytrack::gcs
