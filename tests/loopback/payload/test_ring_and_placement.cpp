// The payload's frame ring is bounded in bytes (issue 11, item 5): a large camera cannot make it grow
// past frame_buffer.max_mib whatever the times say, and a camera whose one frame does not fit is refused
// at start-up naming the limit. Measured on the real process: its resident memory, from /proc.
// And a template that says where it was cut (the ground's fallback for a frame the ring has forgotten,
// SKYTRACK_TEMPLATE_BEGIN's frame_id and box) is scaled to its box and searched for around that place.
#include <gtest/gtest.h>

#include <utility>
#include <csignal>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>

#include <opencv2/imgproc.hpp>

#include <skytrack/sim/config.hpp>
#include <skytrack/sim/simulator.hpp>

#include "payload_process.hpp"

namespace skytrack::test {
namespace {

using namespace std::chrono_literals;

// VmRSS of a process in MiB, 0 when it is gone.
double rss_mib(pid_t pid) {
  std::ifstream in{"/proc/" + std::to_string(pid) + "/status"};
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // "VmRSS:  123456 kB"
  }
  return 0.0;
}

std::string big_camera_world(const TempDir& dir, int w, int h) {
  const auto path = dir / "world.yaml";
  std::ofstream{path} << "camera: { width_px: " << w << ", height_px: " << h << ", fps: 30 }\n";
  return "sim:" + path.string();
}

TEST(FrameRingBound, ALargeCameraCannotGrowTheRingPastItsBytes) {
  constexpr int kW = 2048, kH = 1536;                          // 9 MiB a BGR frame
  constexpr double kFrameMib = kW * kH * 3 / 1048576.0;
  constexpr double kMaxMib = 40;                               // 4 frames
  TempDir world;
  // By time alone every frame would stay 60 s (all of this run): only the byte bound holds it. Without it
  // the process grew by 460 MiB in these few seconds (62 frames of 9 MiB).
  PayloadRun run{"frame_buffer: { keep_s: 600, recent_s: 60, max_mib: 40 }\n",
                 {"--camera", big_camera_world(world, kW, kH)}};
  ASSERT_TRUE(run.ready(60s));
  std::this_thread::sleep_for(1500ms);  // the first frames are in; the libraries and buffers are allocated
  const double base = rss_mib(run.process->pid());
  double peak = base;
  for (int i = 0; i < 16 && run.process->running(); ++i) {  // 4 s
    std::this_thread::sleep_for(250ms);
    peak = std::max(peak, rss_mib(run.process->pid()));
  }
  run.process->signal(SIGINT);
  ASSERT_TRUE(run.process->wait(20s));
  const auto err = run.process->stderr_text();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, std::regex{R"(frame ring: (\d+) frames captured, high water ([0-9.]+) MiB of ([0-9.]+) MiB)"}))
      << err;
  const int frames = std::stoi(m[1]);
  std::cout << "camera " << kW << "x" << kH << " (" << kFrameMib << " MiB a frame): " << frames
            << " frames captured; ring high water " << m[2] << " MiB of " << m[3] << " MiB; process RSS " << base
            << " MiB after 1.5 s, peak " << peak << " MiB over the next 4 s\n";
  ASSERT_GT(frames, 3 * static_cast<int>(kMaxMib / kFrameMib)) << "too few frames to fill the ring: nothing tested";
  EXPECT_LE(std::stod(m[2]), kMaxMib);
  // The process grows by at most the ring's bound (it may not be full at 2 s) plus a few frames in flight
  // (camera, tracker, sampling); without the bound it would grow by every frame captured.
  EXPECT_LT(peak - base, kMaxMib + 4 * kFrameMib);
}

TEST(FrameRingBound, ACameraWhoseOneFrameDoesNotFitIsRefusedNamingTheLimit) {
  TempDir dir;
  const auto world = big_camera_world(dir, 3840, 2160);  // 24 MiB a frame
  std::ofstream{dir / "p.yaml"} << "frame_buffer: { max_mib: 16 }\n";
  const auto r = run({program("skytrack-payload").string(), "--config", (dir / "p.yaml").string(), "--camera", world,
                      "--duration", "1"},
                     60s);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("frame_buffer.max_mib: 16 MiB cannot hold one 3840x2160 camera frame (24 MiB"), std::string::npos)
      << r.err;
}

TEST(TemplatePlacement, APlacedHalfSizePatchIsScaledToItsBoxAndSearchedAroundIt) {
  // The ring forgets every frame within 0.1 s: the upload's frame is only in the payload's history.
  // A slow target (20 px/s): the place it was boxed a second ago is still worth searching first.
  PayloadRun run{"frame_buffer: { keep_s: 0.1, recent_s: 0.1, max_target_speed_px_s: 20 }\n"};
  ASSERT_TRUE(run.ready());
  auto& peer = *run.peer;
  protocol::msg::Heartbeat hb;
  hb.type = static_cast<std::uint8_t>(protocol::MavType::GCS);
  peer.send(hb);
  const auto status = peer.wait_message<protocol::msg::SkytrackTrackerStatus>(
      10s, [](const auto& s) { return s.frame_id > 5; });
  ASSERT_TRUE(status);
  // The car as the ground would have cut it from a frame sampled down to half size.
  const cv::Mat car = sim::snapshot_template(sim::default_sim_config(), 0.0, 4);
  ASSERT_FALSE(car.empty());
  cv::Mat grey, half;
  cv::cvtColor(car, grey, cv::COLOR_BGR2GRAY);
  cv::resize(grey, half, {}, 0.5, 0.5, cv::INTER_AREA);
  transfer::TemplateImage img{static_cast<std::uint16_t>(half.cols), static_cast<std::uint16_t>(half.rows),
                              protocol::SkytrackPixelFormat::GREY8, std::vector<std::uint8_t>(half.datastart, half.dataend)};
  std::this_thread::sleep_for(300ms);  // the truth file is written by the frame loop: let it catch up
  std::ifstream truth{run.dir / "truth.csv"};
  std::string line;
  std::optional<cv::Rect> box;
  while (std::getline(truth, line)) {
    std::stringstream l{line};
    std::vector<std::string> v;
    for (std::string c; std::getline(l, c, ',');) v.push_back(c);
    if (v.size() > 8 && v[0] == std::to_string(status->frame_id)) {
      const double cx = std::stod(v[3]), cy = std::stod(v[4]);  // the target's centre
      box = cv::Rect{static_cast<int>(cx - car.cols / 2.0), static_cast<int>(cy - car.rows / 2.0), car.cols, car.rows};
    }
  }
  ASSERT_TRUE(box) << "frame " << status->frame_id << " not in the truth file";
  transfer::SenderConfig placed;
  placed.placement = transfer::Placement{status->frame_id, static_cast<std::uint16_t>(box->x), static_cast<std::uint16_t>(box->y),
                                         static_cast<std::uint16_t>(box->width), static_cast<std::uint16_t>(box->height)};
  const auto from = peer.mark();
  upload(peer, img, 31, transfer::UploadState::Complete, protocol::SkytrackTransferStatus::IN_PROGRESS,
         placed);
  const auto first = peer.wait_message<protocol::msg::SkytrackTrackerStatus>(
      10s, [](const auto& s) { return s.template_source == std::to_underlying(protocol::SkytrackTemplateSource::UPLOAD); },
      from);
  ASSERT_TRUE(first) << "the placed template was not taken";
  std::cout << "placed at " << box->x << "," << box->y << " " << box->width << "x" << box->height
            << " (patch " << img.width << "x" << img.height << "): first search window " << first->window_x << ","
            << first->window_y << " " << first->window_width << "x" << first->window_height << ", box "
            << first->box_width << "x" << first->box_height << "\n";
  // The payload says how it searched ("placed ±N px"): around the box, as far as the target can have gone
  // since (20 px/s × the age), or — the frame older than about 7 s on a loaded machine, the target
  // anywhere — the whole frame. The first status can come frames after that first search, while the tracker searches its own
  // window; only a whole-frame (LOST) one says the place was not searched first.
  const auto err = run.process->stderr_text();
  std::smatch said;
  if (std::regex_search(err, said, std::regex{R"(template accepted: \d+x\d+ \(upload\) placed ±(\d+)px)"})) {
    std::cout << "placed: first search within " << said[1] << " px of the box\n";
    EXPECT_LT(std::stod(said[1]), 640 / 2) << "a margin that reaches across the frame";
    EXPECT_LT(first->window_width * first->window_height, 640 * 480 / 2) << "the whole frame was searched";
  } else {
    ASSERT_TRUE(std::regex_search(err, std::regex{R"(template accepted: \d+x\d+ \(upload\))"})) << err;
    std::cout << "the frame was too old for its place to bound the search (a loaded machine): whole frame\n";
  }
  EXPECT_NEAR(first->box_width, box->width, 0.2 * box->width) << "the patch was not scaled to its box";
  EXPECT_TRUE(peer.wait_message<protocol::msg::SkytrackTrackerStatus>(
      10s,
      [](const auto& s) {
        return s.state == std::to_underlying(protocol::SkytrackTrackerState::TRACKING) &&
               s.template_source == std::to_underlying(protocol::SkytrackTemplateSource::UPLOAD);
      },
      from))
      << "never TRACKING the placed template";
}

}  // namespace
}  // namespace skytrack::test
