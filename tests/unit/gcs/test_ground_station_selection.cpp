// GroundStation's selections: a box names the frame it was drawn on, goes up in the camera's pixels,
// is resent until answered, and falls back to uploading the ground's own patch when the payload no
// longer has the frame (the paper's way).
#include <opencv2/imgcodecs.hpp>

#include "skytrack/transfer/frame_transfer.hpp"
#include "station_fixture.hpp"

namespace skytrack::gcs::station_test {
namespace {

// The box a selection names, in the frame size it names, compared in one go.
struct SentBox {
  int x, y, width, height, frame_width, frame_height;
  friend bool operator==(const SentBox&, const SentBox&) = default;
  friend std::ostream& operator<<(std::ostream& o, const SentBox& b) {
    return o << b.x << "," << b.y << " " << b.width << "x" << b.height << " in " << b.frame_width << "x" << b.frame_height;
  }
};
SentBox box_of(const msg::SkytrackTrackSelection& s) {
  return {s.x, s.y, s.width, s.height, s.frame_width, s.frame_height};
}

// The payload's answer to selection `id` on frame `frame_id`: it no longer has that frame.
void camera_answers_unknown_frame(GroundStation& gs, std::uint16_t id, std::uint32_t frame_id) {
  msg::SkytrackSelectionResult r;
  r.request_id = id;
  r.frame_id = frame_id;
  r.result = std::to_underlying(protocol::SkytrackSelectionStatus::UNKNOWN_FRAME);
  gs.on_message(r, 1, kCamera);
}

// The camera's tracker status, saying its frames are 640x480 (sampled frames may come down smaller).
void camera_says_640x480(GroundStation& gs) {
  msg::SkytrackTrackerStatus s;
  s.frame_width = 640;
  s.frame_height = 480;
  gs.on_message(s, 1, kCamera);
}

TEST_F(Station, SelectionNamesItsFrameAndIsResentUntilAnswered) {
  const auto id = gs.select(777, PixelRect{10, 20, 30, 40}, 640, 480);
  run_for(2500ms);
  const auto sel = sent<msg::SkytrackTrackSelection>();
  ASSERT_GE(sel.size(), 3u);
  EXPECT_EQ(sel[0].frame_id, 777u);
  EXPECT_EQ(sel[0].x, 10);
  EXPECT_EQ(sel[0].height, 40);
  EXPECT_EQ(sel[0].frame_width, 640);
  EXPECT_EQ(sel[1].request_id, sel[0].request_id) << "a resend keeps the request id";
  camera_answers_unknown_frame(gs, id, 777);
  const auto o = gs.selection_outcome(id);
  ASSERT_TRUE(o.has_value());
  EXPECT_FALSE(o->accepted());
  EXPECT_TRUE(o->describe().starts_with("UNKNOWN_FRAME")) << o->describe();
}

TEST_F(Station, EmptyTemplateIsRefusedBeforeSending) {
  transfer::TemplateImage empty;
  auto r = gs.upload_template(empty);
  EXPECT_FALSE(r.has_value());
}

TEST_F(Station, SelectionOnAScaledFrameIsSentInCameraPixels) {
  camera_says_640x480(gs);
  gs.select(5, PixelRect{100, 50, 20, 10}, 320, 240);  // drawn on a half-size sampled frame
  const auto sel = sent<msg::SkytrackTrackSelection>();
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_EQ(box_of(sel[0]), (SentBox{200, 100, 40, 20, 640, 480}));
}

// A live picture is 320x240 of a 640x480 camera (CAMERA_INFORMATION), and no tracker status has said the
// camera's size yet: the box goes up in the camera's pixels all the same.
TEST_F(Station, SelectionOnALivePictureIsScaledToTheCameraInformationSize) {
  msg::CameraInformation ci;
  ci.resolution_h = 640;
  ci.resolution_v = 480;
  gs.on_message(ci, 1, 100);
  gs.select(9001, PixelRect{30, 40, 24, 16}, 320, 240);
  const auto sel = sent<msg::SkytrackTrackSelection>();
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_EQ(sel[0].frame_id, 9001u);
  EXPECT_EQ(box_of(sel[0]), (SentBox{60, 80, 48, 32, 640, 480}));
}

// The paper's way as the fallback: the payload no longer has the selected frame, so the ground cuts the
// patch from its own copy and uploads it with where it was cut; a real TemplateReceiver stands for the
// payload's side of the transfer.
TEST_F(Station, UnknownFrameFallsBackToUploadingTheGroundsOwnPatchWithItsPlace) {
  camera_says_640x480(gs);  // sampled frames come down at 320x240
  cv::Mat shown(240, 320, CV_8UC1);
  cv::randu(shown, 0, 255);
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", shown, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  for (const auto& chunk : transfer::chunk_frame({4242, 0, 320, 240}, jpeg)) gs.on_message(chunk, 1, 100);
  ASSERT_TRUE(gs.latest_frame().has_value());

  const auto id = gs.select(4242, PixelRect{100, 50, 11, 18}, 320, 240);
  camera_answers_unknown_frame(gs, id, 4242);
  EXPECT_FALSE(gs.selection_outcome(id).has_value()) << "not final: the fallback upload is under way";

  transfer::TemplateReceiver payload;
  std::optional<msg::SkytrackTemplateBegin> begin;
  std::optional<transfer::TemplateImage> received;
  for (int i = 0; i < 200 && !received; ++i) {
    clock.advance(10ms);
    gs.tick();
    while (auto m = gs.next_bulk()) {
      std::optional<msg::SkytrackTemplateAck> ack;
      if (const auto* b = std::get_if<msg::SkytrackTemplateBegin>(&*m)) {
        begin = *b;
        ack = payload.on_begin(*b, 255, 190, clock.now());
      } else if (const auto* c = std::get_if<msg::SkytrackTemplateChunk>(&*m)) {
        ack = payload.on_chunk(*c, clock.now());
      }
      if (ack) gs.on_message(*ack, 1, 100);
      if ((received = payload.take_completed())) break;
    }
  }
  ASSERT_TRUE(begin.has_value()) << "no upload started";
  ASSERT_TRUE(received.has_value()) << "the upload did not complete";
  // Where it was cut, in camera pixels: the payload searches there and scales the patch to that box.
  EXPECT_EQ(begin->frame_id, 4242u);
  EXPECT_EQ(begin->box_x, 200);
  EXPECT_EQ(begin->box_y, 100);
  EXPECT_EQ(begin->box_width, 22);
  EXPECT_EQ(begin->box_height, 36);
  // The patch is the ground's copy under the box, grey, at the size shown.
  EXPECT_EQ(received->width, 11);
  EXPECT_EQ(received->height, 18);
  cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
  const cv::Mat expected = decoded(cv::Rect(100, 50, 11, 18)).clone();
  EXPECT_EQ(std::vector<std::uint8_t>(expected.datastart, expected.dataend), received->bytes);

  gs.on_message(payload.finish(protocol::SkytrackTransferStatus::COMPLETE), 1, 100);
  run_for(20ms);
  const auto o = gs.selection_outcome(id);
  ASSERT_TRUE(o.has_value());
  EXPECT_TRUE(o->fell_back);
  EXPECT_TRUE(o->accepted()) << o->describe();
}

TEST_F(Station, UnknownFrameForAFrameThisStationNeverSawStaysARefusal) {
  const auto id = gs.select(99, PixelRect{10, 10, 20, 20}, 320, 240);
  camera_answers_unknown_frame(gs, id, 99);
  const auto o = gs.selection_outcome(id);
  ASSERT_TRUE(o.has_value());
  EXPECT_FALSE(o->accepted());
  EXPECT_FALSE(o->fell_back);
  EXPECT_NE(o->describe().find("did not receive that frame"), std::string::npos) << o->describe();
  EXPECT_FALSE(gs.next_bulk().has_value());
}

}  // namespace
}  // namespace skytrack::gcs::station_test
