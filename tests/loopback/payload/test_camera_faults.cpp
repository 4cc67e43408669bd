// The payload's frame loop (the code skytrack-payload runs) when something fails at run time: a real
// images: camera whose frame files vanish and come back, on a FakeClock stepped the way FrameLoopThread
// sleeps (until next_step_at()). The loop must say so once, ask the camera again only at backing-off
// intervals (not at once, which spun the thread), keep serving the gimbal, and say when the camera is
// back. And an exception out of a step stops tracking and is reported, instead of printed and ignored.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include <skytrack/camera/camera.hpp>
#include <skytrack/gimbal/factory.hpp>
#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;

// Counts the reads that reach the camera (the real one underneath answers them).
class CountedCamera final : public camera::Camera {
 public:
  explicit CountedCamera(std::unique_ptr<camera::Camera> inner) : inner_{std::move(inner)} {}
  [[nodiscard]] expected<camera::Frame, camera::CameraError> read() override {
    ++reads;
    return inner_->read();
  }
  [[nodiscard]] camera::CameraInfo info() const override { return inner_->info(); }
  int reads = 0;

 private:
  std::unique_ptr<camera::Camera> inner_;
};

struct Rig {
  test::TempDir dir{"skytrack-camera-faults"};
  FakeClock clock;
  std::unique_ptr<gimbal::GimbalDriver> driver;
  std::unique_ptr<CountedCamera> camera;
  LoopStats stats;
  std::vector<StatusEvent> events;
  std::unique_ptr<FrameLoop> loop;
  int steps = 0;

  Rig() {
    write_frames();
    auto d = gimbal::make_driver(gimbal::GimbalConfig{}, clock.now());
    EXPECT_TRUE(d) << d.error().message;
    driver = std::move(*d);
    camera::CameraOptions o;
    o.pacing = camera::Pacing::fast;
    o.loop = true;
    auto c = camera::open_camera("images:" + dir.path().string(), o, clock);
    EXPECT_TRUE(c) << c.error().message();
    camera = std::make_unique<CountedCamera>(std::move(*c));
    FrameLoopSettings fs;
    fs.frames_hz = 0;
    fs.camera_backoff = {100ms, 1600ms};
    fs.idle_step = 20ms;
    loop = std::make_unique<FrameLoop>(fs, *camera, *driver, clock, stats, [this](LoopEvent e) {
      if (auto* s = std::get_if<StatusDone>(&e)) events.push_back(s->event);
    });
  }
  void write_frames() {
    for (int i = 0; i < 4; ++i) {
      cv::Mat img(48, 64, CV_8UC3);
      cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
      cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), img);
    }
  }
  void remove_frames() {
    for (const auto& e : std::filesystem::directory_iterator{dir.path()}) std::filesystem::remove(e.path());
  }
  // Steps like FrameLoopThread: a frame period after a frame, else until the loop says it is due.
  void run_for(std::chrono::milliseconds d) {
    const auto end = clock.now() + d;
    while (clock.now() < end) {
      const bool framed = loop->step();
      ++steps;
      const auto wait = loop->until_next_step();
      clock.advance(framed || wait <= 0ns ? std::chrono::nanoseconds{33ms} : wait);
    }
  }
  [[nodiscard]] int count(EventKind k) const {
    int n = 0;
    for (const auto& e : events) n += e.kind == k;
    return n;
  }
};

TEST(FrameLoopCameraFaults, VanishedFramesAreReportedOnceRetriedWithBackoffAndTheCameraComesBack) {
  Rig rig;
  rig.run_for(500ms);
  ASSERT_GT(rig.loop->frames(), 10U);
  EXPECT_EQ(rig.count(EventKind::camera_failed), 0);

  rig.remove_frames();  // the card is pulled
  const int reads_before = rig.camera->reads;
  const int steps_before = rig.steps;
  rig.run_for(10s);
  const int reads = rig.camera->reads - reads_before;
  // Waits of 100, 200, 400, 800, then 1600 ms: about ten reads in 10 s, where an unpaced loop asks
  // again at once, every step.
  EXPECT_GE(reads, 8);
  EXPECT_LE(reads, 12);
  EXPECT_GE(rig.steps - steps_before, 400) << "the gimbal must still be served every idle_step (20 ms)";
  ASSERT_EQ(rig.count(EventKind::camera_failed), 1) << "one report per outage, not one per retry";
  const auto failed = std::find_if(rig.events.begin(), rig.events.end(),
                                   [](const StatusEvent& e) { return e.kind == EventKind::camera_failed; });
  EXPECT_EQ(failed->severity, protocol::MavSeverity::ERROR);
  EXPECT_NE(failed->text.find("camera failed"), std::string::npos) << failed->text;
  const auto snap = rig.loop->snapshot();
  EXPECT_FALSE(snap.camera_ok);
  EXPECT_NE(snap.camera_error.find("frame file gone"), std::string::npos) << snap.camera_error;
  EXPECT_GT(rig.loop->next_step_at(), rig.clock.now()) << "a down camera must let the thread sleep";

  rig.write_frames();  // back in
  const auto frames_before = rig.loop->frames();
  rig.run_for(2s);  // longer than the longest wait
  EXPECT_GT(rig.loop->frames(), frames_before) << "the camera was not asked again";
  EXPECT_EQ(rig.count(EventKind::camera_back), 1);
  EXPECT_TRUE(rig.loop->snapshot().camera_ok);

  rig.remove_frames();  // a new outage starts again at the shortest wait: reads at 0, 0.1, 0.3, 0.7 s
  const int reads_at_second_outage = rig.camera->reads;
  rig.run_for(1s);
  EXPECT_EQ(rig.count(EventKind::camera_failed), 2);
  EXPECT_GE(rig.camera->reads - reads_at_second_outage, 4);
}

}  // namespace
}  // namespace skytrack::payload

namespace skytrack::payload {
namespace {

// No input the project knows of makes the loop throw any more (frames of another size or depth, tiny
// frames: the tracker refuses them by name), so the last line of defence is tested by injection: a
// real sim gimbal whose poll() throws on request, as OpenCV's cv::Exception or a driver bug would.
class ThrowingDriver final : public gimbal::GimbalDriver {
 public:
  explicit ThrowingDriver(gimbal::GimbalDriver& inner) : inner_{inner} {}
  [[nodiscard]] expected<void, gimbal::DriverError> command(const gimbal::Setpoint& sp) override {
    return inner_.command(sp);
  }
  void poll(MonoTime now) override {
    if (throwing) throw std::runtime_error{"driver bug"};
    inner_.poll(now);
  }
  [[nodiscard]] gimbal::Attitude attitude() const override { return inner_.attitude(); }
  [[nodiscard]] gimbal::Health health() const override { return inner_.health(); }
  [[nodiscard]] const gimbal::Capabilities& capabilities() const override { return inner_.capabilities(); }
  bool throwing = false;

 private:
  gimbal::GimbalDriver& inner_;
};

TEST(FrameLoopFaults, AnExceptionStopsTrackingAndIsReportedOnceThenTheLoopGoesOn) {
  Rig rig;
  ThrowingDriver driver{*rig.driver};
  std::vector<StatusEvent> events;
  FrameLoopSettings fs;
  fs.frames_hz = 0;
  FrameLoop loop{fs, *rig.camera, driver, rig.clock, rig.stats, [&](LoopEvent e) {
    if (auto* s = std::get_if<StatusDone>(&e)) events.push_back(s->event);
  }};
  const auto step = [&] {
    const bool ok = loop.step();
    rig.clock.advance(33ms);
    return ok;
  };
  cv::Mat patch(16, 16, CV_8UC3);
  cv::randu(patch, cv::Scalar::all(0), cv::Scalar::all(255));
  loop.push(TemplateRequest{patch, TemplateSource::stored, true, std::nullopt});
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(step());
  ASSERT_NE(loop.snapshot().phase, TrackPhase::idle);

  driver.throwing = true;  // every step faults from here
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(step()) << "a step that threw reported a frame";
  const auto faults = std::count_if(events.begin(), events.end(),
                                    [](const StatusEvent& e) { return e.kind == EventKind::loop_fault; });
  EXPECT_EQ(faults, 1) << "one report for a run of faulty steps";
  const auto fault = std::find_if(events.begin(), events.end(),
                                  [](const StatusEvent& e) { return e.kind == EventKind::loop_fault; });
  ASSERT_NE(fault, events.end());
  EXPECT_EQ(fault->text, "frame loop fault: driver bug");
  EXPECT_EQ(fault->severity, protocol::MavSeverity::ERROR);
  EXPECT_EQ(std::count_if(events.begin(), events.end(),
                          [](const StatusEvent& e) { return e.kind == EventKind::tracking_stopped; }),
            1);
  EXPECT_EQ(loop.snapshot().faults, 5U);
  EXPECT_EQ(loop.snapshot().phase, TrackPhase::idle) << "tracking must stop: its state is not to be trusted";

  driver.throwing = false;  // the loop goes on, holding the gimbal, until a new target comes
  EXPECT_TRUE(step());
  EXPECT_EQ(loop.snapshot().phase, TrackPhase::idle);
  driver.throwing = true;  // a fault after a clean frame is news again
  EXPECT_FALSE(step());
  EXPECT_EQ(std::count_if(events.begin(), events.end(),
                          [](const StatusEvent& e) { return e.kind == EventKind::loop_fault; }),
            2);
}

}  // namespace
}  // namespace skytrack::payload
