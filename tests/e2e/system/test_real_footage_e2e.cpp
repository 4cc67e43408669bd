// Issue 6, end-to-end test 6: real footage, closed loop. skytrack-payload runs a crop: camera over
// ../shared/data/sequences/CarChase2 (a 640x480 window over the 1280x720 frames, moved by the simulated
// gimbal's pointing), skytrack-link is the pass-through, and the operator's ground station (the real gcs
// library, operator_station.hpp) selects the car in the first frame it receives, drawing the box on that
// frame as received (scaled down) from the TLP ground truth and the window the payload cut it from (the
// payload's --crop-csv). The sequence plays in real time from the camera's opening: the payload keeps its
// recent frames (frame_buffer) and cuts the template from its own copy of the frame the operator saw, so the
// selection may arrive frames later. Over the rest of the sequence the car must stay in the view; the
// figures come from every frame the payload captured (its window against the ground truth) and from the
// tracker statuses the ground station received.
#include <gtest/gtest.h>

#include <csignal>

#include "operator_station.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

struct TlpBox {
  double x = 0, y = 0, w = 0, h = 0;
  bool hidden = false;  // TLP's occlusion / out-of-view flag
  [[nodiscard]] cv::Point2d centre() const { return {x + w / 2, y + h / 2}; }
};

// groundtruth_rect.txt: "frame,x,y,w,h,occluded" per line, frame 1 = the folder's first image.
std::vector<TlpBox> read_tlp(const std::filesystem::path& file) {
  std::vector<TlpBox> out;
  std::ifstream in{file};
  for (std::string line; std::getline(in, line);) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::stringstream s{line};
    double frame = 0;
    TlpBox b;
    int occluded = 0;
    if (s >> frame >> b.x >> b.y >> b.w >> b.h >> occluded) {
      b.hidden = occluded != 0;
      out.push_back(b);
    }
  }
  return out;
}

// The operator's selection: the car's box (TLP truth) on the first frame received, as drawn on that frame
// as received (scaled down from the camera's), through the window the payload cut it from.
gcs::PixelRect car_box_as_received(const TlpBox& car, const CropRow& window, double received_width) {
  const double k = received_width / window.width;
  const cv::Rect2d in_view =
      cv::Rect2d{car.x - window.x, car.y - window.y, car.w, car.h} & cv::Rect2d{0, 0, window.width, window.height};
  return {static_cast<int>(std::lround(in_view.x * k)), static_cast<int>(std::lround(in_view.y * k)),
          static_cast<int>(std::lround(in_view.width * k)), static_cast<int>(std::lround(in_view.height * k))};
}

// Every frame the payload captured after the one the operator drew on: the car (ground truth) in its
// window? Beside it, the same frames through a camera that never moved (the first frame's window
// throughout): the car stays inside that view too, so the loop's evidence is the centring.
struct ViewScore {
  int scored = 0, kept = 0, kept_still = 0;
  std::vector<double> centring, centring_still;
};
ViewScore score_views(const std::map<std::uint64_t, CropRow>& windows, const std::vector<TlpBox>& gt,
                      std::uint64_t after_frame, const CropRow& w0) {
  ViewScore v;
  const cv::Rect2d view{0, 0, w0.width, w0.height};
  const cv::Point2d view_centre{w0.width / 2, w0.height / 2};
  for (const auto& [id, w] : windows) {
    if (id <= after_frame || w.source_index >= gt.size()) continue;
    const TlpBox& g = gt[w.source_index];
    if (g.hidden) continue;
    const cv::Point2d car = g.centre() - cv::Point2d{w.x, w.y};
    const cv::Point2d car_still = g.centre() - cv::Point2d{w0.x, w0.y};
    ++v.scored;
    v.kept += view.contains(car);
    v.kept_still += view.contains(car_still);
    v.centring.push_back(cv::norm(car - view_centre));
    v.centring_still.push_back(cv::norm(car_still - view_centre));
  }
  return v;
}

// The tracker's own reports (what the ground station saw) against the truth through the same windows.
struct TrackerScore {
  int statuses = 0, tracking = 0, on_car = 0;
  std::vector<double> reported_centring, tracker_error;
};
TrackerScore score_statuses(const std::vector<msg::SkytrackTrackerStatus>& st,
                            const std::map<std::uint64_t, CropRow>& windows, const std::vector<TlpBox>& gt,
                            std::uint64_t locked_frame) {
  TrackerScore t;
  for (const auto& s : st) {
    const auto it = windows.find(s.frame_id);
    if (s.frame_id <= locked_frame || it == windows.end() || it->second.source_index >= gt.size()) continue;
    const TlpBox& g = gt[it->second.source_index];
    if (g.hidden) continue;
    ++t.statuses;
    if (s.state != kStateTracking) continue;
    ++t.tracking;
    const cv::Point2d est{s.x, s.y};
    const cv::Point2d car = g.centre() - cv::Point2d{it->second.x, it->second.y};
    t.reported_centring.push_back(cv::norm(est - cv::Point2d{s.frame_width / 2.0, s.frame_height / 2.0}));
    t.tracker_error.push_back(cv::norm(est - car));
    t.on_car += std::abs(est.x - car.x) <= g.w / 2 && std::abs(est.y - car.y) <= g.h / 2;  // in the car's box
  }
  return t;
}

// The tracker statuses the ground station received, and the frame of the first TRACKING one (when the
// payload applied the selection).
std::pair<std::vector<msg::SkytrackTrackerStatus>, std::optional<std::uint64_t>> received_statuses(
    const OperatorStation& op) {
  std::optional<std::uint64_t> locked_frame;
  std::vector<msg::SkytrackTrackerStatus> st;
  for (const auto& wf : op.wire()) {
    if (wf.outgoing) continue;
    if (auto s = wf.frame.as<msg::SkytrackTrackerStatus>()) {
      st.push_back(*s);
      if (!locked_frame && s->state == kStateTracking) locked_frame = s->frame_id;
    }
  }
  return {st, locked_frame};
}

}  // namespace

TEST(EndToEnd, RealFootageCropOverCarChase2TheLoopKeepsTheCarInView) {
  SKYTRACK_REQUIRE_DATA(seq, "sequences/CarChase2");
  const auto gt = read_tlp(seq / "groundtruth_rect.txt");
  ASSERT_GT(gt.size(), 100U) << "no ground truth in " << (seq / "groundtruth_rect.txt");
  SystemOptions o;
  o.seed = 612;
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "20"};
  o.camera_uri = "crop:images:" + (seq / "img").string() + "?width=640&height=480";
  o.start_payload = false;  // the ground station listens first, so it receives the very first frame
  System sys{o};
  OperatorStation op{operator_config(sys)};
  auto& gs = op.gs();
  sys.start_payload();

  // The operator: the first frame received, the car's box on it.
  ASSERT_TRUE(op.run_until([&] { return gs.latest_frame().has_value() && gs.view().tracker.frame_w > 0; }, 40s))
      << "no frame from the payload\n" << sys.payload().stderr_text();
  const auto first = *gs.latest_frame();
  auto windows = read_crop_windows(sys.crop_path());
  ASSERT_TRUE(windows.contains(first.header.frame_id)) << "no crop window for frame " << first.header.frame_id;
  const CropRow w0 = windows.at(first.header.frame_id);
  ASSERT_LT(w0.source_index, gt.size());
  ASSERT_FALSE(gt[w0.source_index].hidden);
  const auto box = car_box_as_received(gt[w0.source_index], w0, first.header.width);
  std::cout << "CarChase2: the first frame received is frame " << first.header.frame_id << " (source image "
            << w0.source_index + 1 << ", window at " << w0.x << "," << w0.y << "), " << first.header.width << "x"
            << first.header.height << "; the car's box on it " << box.x << "," << box.y << " " << box.w << "x"
            << box.h << "\n";
  EXPECT_EQ(first.header.frame_id, windows.begin()->first) << "the first frame the payload captured was not the first sent";
  const auto request = gs.select(first.header.frame_id, box, first.header.width, first.header.height);
  ASSERT_TRUE(op.run_until([&] { return gs.selection_outcome(request).has_value(); }, 15s)) << sys.payload().stderr_text();
  ASSERT_TRUE(gs.selection_outcome(request)->accepted()) << gs.selection_outcome(request)->describe();

  // The loop runs to the end of the sequence.
  MonoTime last_read = op.now();
  std::uint64_t last_index = 0;
  const bool ended = op.run_until(
      [&] {
        if (op.now() - last_read < 500ms) return false;
        last_read = op.now();
        windows = read_crop_windows(sys.crop_path());
        if (!windows.empty()) last_index = windows.rbegin()->second.source_index;
        return last_index + 1 >= gt.size();
      },
      90s);
  op.run_for(500ms);  // the last statuses
  ASSERT_TRUE(ended) << "the sequence did not play to its end (source image " << last_index + 1 << ")\n"
                     << sys.payload().stderr_text();
  windows = read_crop_windows(sys.crop_path());
  const auto [st, locked_frame] = received_statuses(op);
  ASSERT_TRUE(locked_frame) << "the payload never reported TRACKING";
  const auto v = score_views(windows, gt, first.header.frame_id, w0);
  const auto t = score_statuses(st, windows, gt, *locked_frame);

  const double lag_s = static_cast<double>(windows.at(*locked_frame).source_index - w0.source_index) / 30.0;
  std::cout << "CarChase2: selection accepted; the first TRACKING status is for frame " << *locked_frame
            << " (source image " << windows.at(*locked_frame).source_index + 1 << ", " << lag_s
            << " s of footage after the frame drawn on)\n"
            << "CarChase2: " << windows.size() << " frames captured of " << gt.size() << " images; " << v.scored
            << " scored (car not hidden), car inside the 640x480 view in " << v.kept << " ("
            << 100.0 * v.kept / std::max(1, v.scored) << " %), centring error median " << percentile(v.centring, 0.5)
            << " px, p95 " << percentile(v.centring, 0.95) << " px (ground truth through the crop windows); a camera "
            << "that never moved: in view in " << v.kept_still << ", centring error median "
            << percentile(v.centring_still, 0.5) << " px, p95 " << percentile(v.centring_still, 0.95) << " px\n"
            << "CarChase2: tracker statuses " << t.statuses << ", TRACKING " << t.tracking
            << ", the estimate inside the car's box " << t.on_car << "; estimate vs truth median "
            << percentile(t.tracker_error, 0.5) << " px, reported centring median "
            << percentile(t.reported_centring, 0.5) << " px\n";

  sys.payload().signal(SIGINT);
  EXPECT_TRUE(sys.payload().wait(15s));
  ASSERT_GT(v.scored, 300);
  // Measured (3 runs, 2 shared cores): in view in every scored frame; centring median 8-9 px, p95 ~28 px,
  // against 40 / 93 px for a camera that never moved. Bounds with margin:
  EXPECT_GE(v.kept, v.scored * 98 / 100);
  EXPECT_LT(percentile(v.centring, 0.5), 20.0);
  EXPECT_LT(percentile(v.centring, 0.95), 55.0);
  ASSERT_GT(t.statuses, 100);
  EXPECT_GE(t.tracking, t.statuses * 9 / 10);
  EXPECT_GE(t.on_car, t.tracking * 9 / 10);
}

// --crop-csv is for crop: cameras only, and a file it cannot write is named: clear errors, non-zero exits.
TEST(EndToEnd, CropCsvRefusedForOtherCamerasAndUnwritablePaths) {
  TempDir dir;
  struct Case {
    std::string what;
    std::vector<std::string> args;
    std::string must_name;
  };
  const std::vector<Case> cases{
      {"sim camera", {"--camera", "sim:", "--crop-csv", (dir / "crop.csv").string()}, "not a crop: camera"},
      {"unwritable file",
       {"--camera", "crop:images:" + (source_dir() / "config/missions/templates").string(), "--crop-csv",
        "/proc/skytrack-no-such-place/crop.csv"},
       "/proc/skytrack-no-such-place/crop.csv"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv{program("skytrack-payload").string(), "--duration", "5"};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto r = run(argv, 30s);
    EXPECT_FALSE(r.timed_out) << c.what;
    EXPECT_NE(r.exit_code, 0) << c.what;
    EXPECT_LT(r.exit_code, 128) << c.what << ": crashed\n" << r.err;
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.what << ": the message does not name it:\n"
                                                          << r.err;
    EXPECT_NE(r.err.find("--crop-csv"), std::string::npos) << c.what << ":\n" << r.err;
  }
}
