// The payload's own frame loop (FrameLoop: camera → tracker → control law → driver, the code
// skytrack-payload runs) closed through the simulated gimbal, faster than real time: a FakeClock is
// stepped one frame period per frame and the cameras run in fast pacing, so 60 simulated seconds
// take what the CPU needs, not 60 s. Figures are printed; the asserted radii are stated below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <skytrack/camera/camera.hpp>
#include <skytrack/gimbal/factory.hpp>
#include <skytrack/gimbal/sim_gimbal.hpp>
#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/sim/simulator.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Rig {
  FakeClock clock;
  std::unique_ptr<gimbal::GimbalDriver> driver;
  gimbal::SimGimbal* sim = nullptr;
  std::unique_ptr<camera::Camera> camera;
  LoopStats stats;
  std::vector<LoopEvent> events;
  std::unique_ptr<FrameLoop> loop;

  explicit Rig(const std::string& uri, camera::CameraOptions o, FrameLoopSettings fs = {}) {
    auto d = gimbal::make_driver(gimbal::GimbalConfig{}, clock.now());
    EXPECT_TRUE(d) << d.error().message;
    driver = std::move(*d);
    sim = dynamic_cast<gimbal::SimGimbal*>(driver.get());
    o.pacing = camera::Pacing::fast;
    auto c = camera::open_camera(uri, o, clock, [this](MonoTime t) {
      sim->step(t);
      const auto a = sim->true_attitude();
      return camera::Pointing{a.pan_rad, a.tilt_rad};
    });
    EXPECT_TRUE(c) << c.error().message();
    camera = std::move(*c);
    fs.frames_hz = 0;
    loop = std::make_unique<FrameLoop>(fs, *camera, *driver, clock, stats,
                                       [this](LoopEvent e) { events.push_back(std::move(e)); });
    clock.advance(10ms);  // stands in for the processing time between capture and command
  }
  [[nodiscard]] double frame_period_s() const { return 1.0 / camera->info().fps; }
  bool step() {
    const bool ok = loop->step();
    clock.advance(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(frame_period_s())));
    return ok;
  }
};

TEST(PayloadClosedLoop, SimTargetStaysCentredForSixtySimulatedSeconds) {
  std::map<std::uint64_t, sim::GroundTruth> truth;
  camera::CameraOptions o;
  o.on_sim_truth = [&truth](std::uint64_t id, const sim::GroundTruth& t) { truth[id] = t; };
  Rig rig{"sim:", o};
  const cv::Mat patch = sim::snapshot_template(sim::default_sim_config(), 0.0, 4);
  ASSERT_FALSE(patch.empty());
  rig.loop->push(TemplateRequest{patch, TemplateSource::stored, true, std::nullopt});

  const auto info = rig.camera->info();
  const cv::Point2d centre{info.width_px / 2.0, info.height_px / 2.0};
  const int frames = static_cast<int>(std::lround(60.0 / rig.frame_period_s()));
  std::vector<double> error_px;
  int locked_at = -1;
  int tracking_frames = 0;
  int in_view = 0;
  double max_turn_rad = 0.0;
  double first_heading = 0.0;
  for (int i = 0; i < frames; ++i) {
    ASSERT_TRUE(rig.step()) << "frame " << i;
    const auto s = rig.loop->snapshot();
    const auto& t = truth.at(s.frame_id);
    if (i == 0) first_heading = t.target_heading_rad;
    max_turn_rad = std::max(max_turn_rad, std::abs(std::remainder(t.target_heading_rad - first_heading, 2 * M_PI)));
    if (s.phase == TrackPhase::tracking && locked_at < 0) locked_at = i;
    if (s.phase == TrackPhase::tracking || s.phase == TrackPhase::coasting) ++tracking_frames;
    if (t.in_view) ++in_view;
    if (std::getenv("SKYTRACK_DEBUG_LOOP") != nullptr && i % 15 == 0) {
      const auto& sp = rig.loop->last_setpoint();
      std::cout << i << " phase " << to_string(s.phase) << " est " << s.position << " truth " << t.target_centre_px
                << " att " << s.attitude.pan_rad << "," << s.attitude.tilt_rad << " sp " << int(sp[gimbal::Axis::pan].mode)
                << ":" << sp[gimbal::Axis::pan].value << "," << sp[gimbal::Axis::tilt].value << " score " << s.score << "\n";
    }
    // Centring is scored from 2 s after the lock (the gimbal has to swing onto the target first).
    if (locked_at >= 0 && i > locked_at + static_cast<int>(2.0 / rig.frame_period_s())) {
      error_px.push_back(cv::norm(t.target_centre_px - centre));
    }
  }
  const auto total = rig.stats.total(rig.clock.now());
  const double median = percentile(error_px, 0.5);
  const double p95 = percentile(error_px, 0.95);
  std::cout << "closed loop sim: " << frames << " frames (" << frames * rig.frame_period_s()
            << " simulated s), lock at frame " << locked_at << ", tracking/coasting " << tracking_frames
            << " frames, target in view " << in_view << "/" << frames << ", target turned up to "
            << max_turn_rad * 180 / M_PI << " deg, centring error median " << median << " px, p95 " << p95
            << " px, max " << percentile(error_px, 1.0) << " px\n";
  ASSERT_GE(locked_at, 0) << "never locked on the stored template";
  EXPECT_LT(locked_at, static_cast<int>(3.0 / rig.frame_period_s())) << "lock took more than 3 s";
  EXPECT_GT(max_turn_rad, M_PI / 2) << "the path must turn the target (this test is about turning targets)";
  EXPECT_EQ(in_view, frames - std::max(0, locked_at)) << "the target left the image";
  // Stated radius: 95 % of the frames within 10 px of the centre, median within 5 px (640x480, 30° fov).
  EXPECT_LT(p95, 10.0);
  EXPECT_LT(median, 5.0);
  EXPECT_GT(total.commands, static_cast<std::uint64_t>(frames - 1));
}

// gimbal.role device: tracking asks the manager (ManagerPointing, one per frame) and never moves the gimbal
// itself; with the test playing the manager (each request back as its setpoint, as the autopilot's
// GIMBAL_DEVICE_SET_ATTITUDE would bring it) the loop closes and the car stays centred; a stop ends with a
// zero-rate request that releases the manager.
TEST(PayloadClosedLoop, DeviceRoleTrackingMovesTheGimbalOnlyThroughTheManager) {
  std::map<std::uint64_t, sim::GroundTruth> truth;
  camera::CameraOptions o;
  o.on_sim_truth = [&truth](std::uint64_t id, const sim::GroundTruth& t) { truth[id] = t; };
  FrameLoopSettings fs;
  fs.ask_manager = true;
  Rig rig{"sim:", o, fs};
  rig.loop->push(TemplateRequest{sim::snapshot_template(sim::default_sim_config(), 0.0, 4), TemplateSource::stored, true,
                                 std::nullopt});
  const auto requests = [&rig] {
    std::vector<ManagerPointing> out;
    for (const auto& e : rig.events) {
      if (const auto* p = std::get_if<ManagerPointing>(&e)) out.push_back(*p);
    }
    rig.events.clear();
    return out;
  };
  const int second = static_cast<int>(std::lround(1.0 / rig.frame_period_s()));
  for (int i = 0; i < second; ++i) ASSERT_TRUE(rig.step());
  const auto unanswered = requests();
  EXPECT_GT(unanswered.size(), static_cast<std::size_t>(second / 2)) << "no requests to the manager";
  EXPECT_TRUE(std::all_of(unanswered.begin(), unanswered.end(), [](const ManagerPointing& p) {
    return !p.stop && std::isfinite(p.setpoint.yaw_rate_rads) && std::isfinite(p.setpoint.pitch_rate_rads);
  }));
  EXPECT_EQ(rig.sim->true_attitude().pan_rad, 0.0) << "the device moved without its manager";
  EXPECT_EQ(rig.sim->true_attitude().tilt_rad, 0.0);
  const cv::Point2d centre{rig.camera->info().width_px / 2.0, rig.camera->info().height_px / 2.0};
  std::vector<double> error_px;
  for (int i = 0; i < 4 * second; ++i) {
    for (const auto& p : requests()) rig.loop->push(ManualRequest{p.setpoint, rig.clock.now()});
    ASSERT_TRUE(rig.step());
    if (i > 2 * second) error_px.push_back(cv::norm(truth.at(rig.loop->snapshot().frame_id).target_centre_px - centre));
  }
  std::cout << "device role through the manager: centring error median " << percentile(error_px, 0.5) << " px, p95 "
            << percentile(error_px, 0.95) << " px; pan " << rig.sim->true_attitude().pan_rad << " rad\n";
  EXPECT_LT(percentile(error_px, 0.95), 20.0);
  rig.loop->push(StopRequest{});
  ASSERT_TRUE(rig.step());
  const auto last = requests();
  ASSERT_FALSE(last.empty());
  EXPECT_TRUE(last.back().stop);
  EXPECT_EQ(last.back().setpoint.yaw_rate_rads, 0.0);
  EXPECT_EQ(last.back().setpoint.pitch_rate_rads, 0.0);
}

std::vector<std::array<double, 5>> read_tlp_truth(const std::filesystem::path& file) {
  std::vector<std::array<double, 5>> out;  // x, y, w, h, occluded
  std::ifstream in{file};
  for (std::string line; std::getline(in, line);) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::stringstream s{line};
    double f = 0, x = 0, y = 0, w = 0, h = 0, occ = 0;
    if (s >> f >> x >> y >> w >> h >> occ) out.push_back({x, y, w, h, occ});
  }
  return out;
}

TEST(PayloadClosedLoop, CropOverCarChase2KeepsTheCarInView) {
  SKYTRACK_REQUIRE_DATA(seq, "sequences/CarChase2");
  const auto gt = read_tlp_truth(seq / "groundtruth_rect.txt");
  ASSERT_FALSE(gt.empty());
  std::map<std::uint64_t, camera::CropWindow> windows;
  camera::CameraOptions o;
  o.crop_width_px = 640;
  o.crop_height_px = 480;
  o.on_crop_window = [&windows](const camera::CropWindow& w) { windows[w.frame_id] = w; };
  Rig rig{"crop:images:" + (seq / "img").string(), o};

  // The operator selects the car on the first frame the payload sent: frame 1.
  ASSERT_TRUE(rig.step());
  const auto& w1 = windows.at(1);
  const auto& g0 = gt.at(w1.source_index);
  const cv::Rect2d in_crop{g0[0] - w1.window_px.x, g0[1] - w1.window_px.y, g0[2], g0[3]};
  rig.loop->push(SelectRequest{ReplyTo{}, 1, 1, in_crop & cv::Rect2d{0, 0, 640, 480}, 640, 480});

  int scored = 0;
  int kept = 0;
  std::vector<double> error_px;
  while (rig.step()) {
    const auto s = rig.loop->snapshot();
    const auto& w = windows.at(s.frame_id);
    if (w.source_index >= gt.size()) break;
    const auto& g = gt[w.source_index];
    if (g[4] != 0) continue;  // TLP: the car is hidden or out of the source view
    const cv::Point2d car{g[0] + g[2] / 2, g[1] + g[3] / 2};
    const cv::Rect2d view{static_cast<double>(w.window_px.x), static_cast<double>(w.window_px.y),
                          static_cast<double>(w.window_px.width), static_cast<double>(w.window_px.height)};
    ++scored;
    if (view.contains(car)) ++kept;
    if (std::getenv("SKYTRACK_DEBUG_LOOP") != nullptr && scored % 30 == 0) {
      std::cout << scored << " phase " << to_string(s.phase) << " est " << s.position << " car-in-view "
                << car - view.tl() << " window " << w.window_px << " score " << s.score << "\n";
    }
    error_px.push_back(cv::norm(car - (view.tl() + cv::Point2d{view.width / 2, view.height / 2})));
    if (w.source_index + 1 >= gt.size()) break;
  }
  const bool selected = std::any_of(rig.events.begin(), rig.events.end(), [](const LoopEvent& e) {
    const auto* d = std::get_if<SelectionDone>(&e);
    return d && d->outcome == protocol::SkytrackSelectionStatus::ACCEPTED;
  });
  std::cout << "closed loop crop:CarChase2: " << scored << " scored frames, car inside the 640x480 view in " << kept
            << ", centring error median " << percentile(error_px, 0.5) << " px, p95 " << percentile(error_px, 0.95)
            << " px\n";
  ASSERT_TRUE(selected) << "the selection on frame 1 was refused";
  ASSERT_GT(scored, 100);
  // Stated: the car's centre stays inside the view in at least 90 % of the scored frames. On this clip a
  // camera that never moves also keeps it in view (centring median ~40 px, p95 ~93 px: the e2e real-footage
  // test measures that), so the loop must also centre it: measured median 8.3 px, p95 ~27 px.
  EXPECT_GE(kept, scored * 9 / 10);
  EXPECT_LT(percentile(error_px, 0.5), 20.0);
  EXPECT_LT(percentile(error_px, 0.95), 55.0);
}

}  // namespace
}  // namespace skytrack::payload

namespace skytrack::payload {
namespace {

// Two joystick watchdogs guard the gimbal: watchdogs.setpoint_timeout_ms (config, 500 ms here) and the
// gimbal law's GMB_MAN_TOUT (a parameter, settable in flight). The shorter one wins: with GMB_MAN_TOUT at
// 0.2 s a frozen stick stops the gimbal after 0.2 s, not 0.5 s. (Simulated time: FakeClock.)
TEST(PayloadManualWatchdog, TheGimbalParameterShortensTheConfiguredSetpointTimeout) {
  camera::CameraOptions o;
  Rig rig{"sim:", o};
  ASSERT_TRUE(rig.loop);
  rig.loop->push(ControlParamRequest{"GMB_MAN_TOUT", 0.2});
  ManualSetpoint sp;
  sp.yaw_rate_rads = 0.3;
  sp.pitch_rate_rads = 0.0;
  rig.loop->push(ManualRequest{sp, rig.clock.now()});
  const MonoTime sent = rig.clock.now();
  double stopped_after_s = -1.0;
  bool moved = false;
  for (int i = 0; i < 40 && stopped_after_s < 0.0; ++i) {
    ASSERT_TRUE(rig.step());
    const auto& out = rig.loop->last_setpoint();
    const double pan_rate = out[gimbal::Axis::pan].value;
    if (pan_rate > 0.1) moved = true;
    if (moved && out[gimbal::Axis::pan].mode == gimbal::AxisMode::rate && pan_rate == 0.0)
      stopped_after_s = seconds_between(sent, out.stamp);
  }
  ASSERT_TRUE(moved) << "the setpoint never moved the gimbal";
  std::cout << "frozen stick: zero rate commanded " << stopped_after_s << " s after the last setpoint\n";
  EXPECT_GT(stopped_after_s, 0.2);
  EXPECT_LT(stopped_after_s, 0.2 + 2.0 * rig.frame_period_s() + 0.011);  // the frame it expired in (+ the rig's 10 ms)
}

}  // namespace
}  // namespace skytrack::payload
