// Issue 13: selection on live video. The real skytrack-payload streams its sim camera (640x480) as H.264 at
// 320x240; the operator's ground station (the real gcs library: Station + LiveVideo, what the console runs)
// learns the stream from VIDEO_STREAM_INFORMATION, decodes it on LiveVideo's thread, and the operator draws
// the car's box on a decoded live picture — in that picture's pixels, from the simulator's truth for the
// frame its SEI stamp names. The selection must name that frame and be scaled to the camera's pixels
// (CAMERA_INFORMATION's 640x480), and the payload must lock onto the car. Before that, the stamp itself is
// checked against the payload's pixels: the live picture stamped N looks like the payload's own sampled JPEG of
// frame N where the car is, more than the live pictures of frames in which the car had moved.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "operator_station.hpp"
#include "skytrack/gcs/client/live_video.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

cv::Rect scaled(const Truth& t, double k) {
  return cv::Rect{static_cast<int>(std::lround(t.box_x * k)), static_cast<int>(std::lround(t.box_y * k)),
                  static_cast<int>(std::lround(t.box_w * k)), static_cast<int>(std::lround(t.box_h * k))};
}

// The mean absolute difference of two pictures inside `r`.
double difference(const cv::Mat& a, const cv::Mat& b, const cv::Rect& r) {
  cv::Mat d;
  cv::absdiff(a(r), b(r), d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// The live pictures of frames near `sampled`'s, compared with it where the car is: the one with its id must be
// closer than every one in which the car stood at least 3 picture pixels away. Returns what failed, "" when it
// holds, nullopt when this sampled frame cannot tell (no car, or no live pictures around it).
std::optional<std::string> stamp_matches_pixels(const std::map<std::uint32_t, cv::Mat>& live, const gcs::ReceivedFrame& sampled,
                                 const std::map<std::uint64_t, Truth>& truth) {
  const std::uint32_t n = sampled.header.frame_id;
  cv::Mat jpeg = cv::imdecode(sampled.jpeg, cv::IMREAD_COLOR);
  if (jpeg.empty() || !live.contains(n) || !truth.contains(n) || !truth.at(n).visible || truth.at(n).occluded) {
    return std::nullopt;
  }
  const cv::Mat& own = live.at(n);
  cv::resize(jpeg, jpeg, own.size(), 0, 0, cv::INTER_AREA);
  const double k = own.cols / 640.0;
  const cv::Rect at_n = scaled(truth.at(n), k);
  std::vector<std::uint32_t> others;
  cv::Rect region = at_n;
  for (std::uint32_t m = n - 8; m <= n + 8; ++m) {
    if (m == n || !live.contains(m) || !truth.contains(m) || !truth.at(m).visible) continue;
    const cv::Rect at_m = scaled(truth.at(m), k);
    if (std::hypot(at_m.x - at_n.x, at_m.y - at_n.y) < 3.0) continue;
    others.push_back(m);
    region |= at_m;
  }
  if (others.empty()) return std::nullopt;  // the car stood still
  region = cv::Rect{region.x - 3, region.y - 3, region.width + 6, region.height + 6} & cv::Rect{{}, own.size()};
  const double d_n = difference(own, jpeg, region);
  std::string out;
  std::cout << "frame " << n << " (sampled JPEG) vs live pictures, in " << region << ": " << n << " -> " << d_n;
  for (const auto m : others) {
    const double d_m = difference(live.at(m), jpeg, region);
    std::cout << ", " << m << " -> " << d_m;
    if (d_m <= d_n) out += "the live picture of frame " + std::to_string(m) + " is as close as frame " + std::to_string(n) + "'s; ";
  }
  std::cout << "\n";
  return out;
}

// The stamp names the pixels' frame: a sampled frame (1 Hz) with live pictures around it.
void expect_stamps_name_their_pixels(OperatorStation& op, System& sys, const std::map<std::uint32_t, cv::Mat>& pictures,
                                     const std::function<void()>& turn) {
  auto& gs = op.gs();
  std::map<std::uint64_t, Truth> truth;
  std::optional<std::string> mismatch;
  std::optional<std::uint32_t> judged;
  ASSERT_TRUE(op.run_until(
      [&] {
        const auto& sampled = gs.latest_frame();
        if (!sampled || sampled->header.frame_id == judged || !pictures.contains(sampled->header.frame_id + 8)) {
          return false;
        }
        judged = sampled->header.frame_id;
        truth = sys.truth();
        mismatch = stamp_matches_pixels(pictures, *sampled, truth);
        return mismatch.has_value();
      },
      20s, turn))
      << "no sampled frame with the car moving and live pictures around it";
  EXPECT_EQ(*mismatch, "");
}

// Locked onto the car: two seconds of TRACKING statuses on the car (the truth for each status's frame).
void expect_locked_on_the_car(OperatorStation& op, System& sys, const std::function<void()>& turn) {
  const std::size_t from = op.wire().size();
  op.run_for(2s, turn);
  const auto truth = sys.truth();
  int tracking = 0, on_car = 0;
  for (std::size_t i = from; i < op.wire().size(); ++i) {
    const auto s = op.wire()[i].outgoing ? std::nullopt : op.wire()[i].frame.as<msg::SkytrackTrackerStatus>();
    if (!s || s->state != kStateTracking || !truth.contains(s->frame_id)) continue;
    ++tracking;
    const Truth& t = truth.at(s->frame_id);
    on_car += std::hypot(s->x - t.x, s->y - t.y) <= 12.0 ? 1 : 0;
  }
  EXPECT_GE(tracking, 10) << "too few TRACKING statuses after the selection";
  EXPECT_EQ(on_car, tracking) << "statuses off the car";
}

}  // namespace

TEST(EndToEnd, ASelectionOnADecodedLivePictureOfAScaledStreamLocksOntoTheCar) {
  SystemOptions o;
  o.seed = 641;
  o.uplink_through_link = false;
  const auto video_port = free_udp_port();
  o.extra_yaml = "video: { enabled: true, udp_host: 127.0.0.1, udp_port: " + std::to_string(video_port) +
                 ", width: 320, height: 240, fps: 15, bitrate_kbps: 800 }\n";
  o.start_payload = false;
  System sys{o};
  auto config = operator_config(sys);
  config.video.listen_address = "127.0.0.1";  // source: auto, the port from the announcement
  OperatorStation op{config};
  auto& gs = op.gs();
  gcs::LiveVideo live{config.video, op.clock(), [](const std::string& text) { std::cout << "  [live] " << text << "\n"; }};
  std::optional<gcs::LiveFrame> picture;
  std::map<std::uint32_t, cv::Mat> pictures;  // the last few seconds of live pictures by frame id
  std::map<std::uint64_t, Truth> truth;
  const auto turn = [&] {  // what the console does each turn
    live.update(gs.view());
    if (auto f = live.take()) {
      picture = std::move(*f);
      if (picture->frame_id) pictures[*picture->frame_id] = picture->image;
      while (pictures.size() > 90) pictures.erase(pictures.begin());
    }
  };
  sys.start_payload();

  expect_stamps_name_their_pixels(op, sys, pictures, turn);

  // A decoded live picture whose frame the simulator's truth has, with the car in it.
  std::optional<Truth> car;
  ASSERT_TRUE(op.run_until(
      [&] {
        if (!live.playing() || !picture || !picture->frame_id) return false;
        truth = sys.truth();
        const auto it = truth.find(*picture->frame_id);
        if (it == truth.end() || !it->second.visible || it->second.occluded) return false;
        car = it->second;
        return true;
      },
      40s, turn))
      << "no stamped live picture: " << live.status() << "\n" << sys.payload().stderr_text();
  EXPECT_EQ(gs.view().video->uri, std::to_string(video_port)) << "the stream came from the announcement";

  ASSERT_EQ(picture->image.size(), cv::Size(320, 240));
  ASSERT_EQ(gs.view().camera_width_px, 640);
  const double k = picture->image.cols / 640.0;
  const gcs::PixelRect box{static_cast<int>(std::lround(car->box_x * k)), static_cast<int>(std::lround(car->box_y * k)),
                           static_cast<int>(std::lround(car->box_w * k)), static_cast<int>(std::lround(car->box_h * k))};
  std::cout << "live picture of frame " << *picture->frame_id << ": the car at " << box.x << "," << box.y << " "
            << box.w << "x" << box.h << " (320x240)\n";
  const std::uint32_t selected = *picture->frame_id;  // `picture` moves on while the loop turns
  const std::size_t mark = op.wire().size();
  const auto request = gs.select(selected, box, picture->image.cols, picture->image.rows);
  ASSERT_TRUE(op.run_until([&] { return gs.selection_outcome(request).has_value(); }, 10s, turn));
  ASSERT_TRUE(gs.selection_outcome(request)->accepted()) << gs.selection_outcome(request)->describe();

  // What went up: the picture's frame, the box in the camera's pixels.
  std::optional<msg::SkytrackTrackSelection> sent;
  for (std::size_t i = mark; i < op.wire().size() && !sent; ++i) {
    if (op.wire()[i].outgoing) sent = op.wire()[i].frame.as<msg::SkytrackTrackSelection>();
  }
  ASSERT_TRUE(sent);
  EXPECT_EQ(sent->frame_id, selected);
  EXPECT_EQ(sent->frame_width, 640);
  EXPECT_NEAR(sent->x, car->box_x, 2.5);
  EXPECT_NEAR(sent->width, car->box_w, 2.5);

  expect_locked_on_the_car(op, sys, turn);
  EXPECT_GT(live.stats().decoded, 10U);
}
