// The ground station's figures:
//  - BM_FrameToCells: what one console redraw of a new frame costs at 100x30 (frame pane 62x21 cells):
//    JPEG decode + overlay + libchafa symbol matching (16 colours, Unicode blocks, and ASCII).
//  - BM_FrameToSixel: the same redraw in sixel mode (frame pane 61x21 cells of 10x20 px, as the console
//    has it at 100x30): JPEG decode + overlay + libchafa's sixel encoder, and the bytes that go to the
//    terminal per image (written once per new frame, not per redraw).
//  - BM_SetpointStream: the joystick streamer driven by the event loop on the real clock for 2 s at
//    20 Hz, as in the console: achieved rate and interval jitter (stddev, worst) of the setpoints.
//  - BM_KeyToSelection: from the Enter key in selection mode to the SKYTRACK_TRACK_SELECTION frame
//    handed to the uplink sender (controller + GroundStation + encoder), in process.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/console/controller.hpp"
#include "skytrack/gcs/console/frame_renderer.hpp"
#include "skytrack/gcs/joystick/streamer.hpp"
#include "skytrack/protocol/frame.hpp"
#include "skytrack/shared/event_loop.hpp"

namespace {
using namespace skytrack;
using namespace skytrack::gcs;

std::vector<std::uint8_t> test_jpeg() {
  cv::Mat img(480, 640, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(img, img, {31, 31}, 8);
  cv::rectangle(img, cv::Rect{300, 220, 36, 22}, cv::Scalar{230, 230, 230}, cv::FILLED);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", img, jpeg);
  return jpeg;
}

void BM_FrameToCells(benchmark::State& state) {
  const auto jpeg = test_jpeg();
  const bool unicode = state.range(0) != 0;
  FrameRenderer r{CellColours::indexed16, unicode};
  FrameOverlay o;
  o.track_box = PixelRect{300, 220, 36, 22};
  o.search_window = PixelRect{260, 190, 120, 90};
  o.caption = "TRACKING 0.95 #1234";
  for (auto _ : state) {
    cv::Mat img = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    draw_overlay(img, o);
    auto grid = r.render(img, 62, 21);  // the frame pane of a 100x30 terminal
    benchmark::DoNotOptimize(grid.cells.data());
  }
  state.SetLabel(unicode ? "640x480 -> 62x21 cells, 16 colours, Unicode blocks" : "ASCII symbols");
}
BENCHMARK(BM_FrameToCells)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_FrameToSixel(benchmark::State& state) {
  const auto jpeg = test_jpeg();
  FrameRenderer r{CellColours::indexed16, true};
  FrameOverlay o;
  o.track_box = PixelRect{300, 220, 36, 22};
  o.search_window = PixelRect{260, 190, 120, 90};
  o.caption = "TRACKING 0.95 #1234";
  std::size_t bytes = 0;
  int w = 0, h = 0;
  for (auto _ : state) {
    cv::Mat img = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    draw_overlay(img, o);
    auto six = r.render_sixel(img, 61, 21, CellPixels{10, 20});
    bytes = six.data.size();
    w = six.width_px;
    h = six.height_px;
    benchmark::DoNotOptimize(six.data.data());
  }
  state.counters["bytes_per_image"] = static_cast<double>(bytes);
  state.SetLabel("640x480 -> " + std::to_string(w) + "x" + std::to_string(h) + " px sixel");
}
BENCHMARK(BM_FrameToSixel)->Unit(benchmark::kMillisecond);

void BM_SetpointStream(benchmark::State& state) {
  SystemClock clock;
  for (auto _ : state) {
    auto loop = link::EventLoop::create(clock);
    SetpointStreamer streamer{StreamPolicy{}};  // at most 20 Hz, the stick always moving
    std::vector<MonoTime> sent;
    const auto start = clock.now();
    auto timer = (*loop)->call_every(std::chrono::milliseconds{10}, [&] {
      const double t = seconds_between(start, clock.now());
      if (streamer.update(ManualRates{0.3 + 0.2 * std::sin(t * 7.0), -0.2}, clock.now())) sent.push_back(clock.now());
      if (clock.now() - start > std::chrono::seconds{2}) (*loop)->stop();
    });
    (*loop)->run();
    (*loop)->cancel(timer);
    std::vector<double> dt;
    for (std::size_t i = 1; i < sent.size(); ++i) dt.push_back(seconds_between(sent[i - 1], sent[i]) * 1e3);
    const double mean = std::accumulate(dt.begin(), dt.end(), 0.0) / static_cast<double>(dt.size());
    double var = 0, worst = 0;
    for (double d : dt) {
      var += (d - mean) * (d - mean);
      worst = std::max(worst, std::abs(d - 50.0));
    }
    state.counters["rate_hz"] = 1000.0 / mean;
    state.counters["jitter_sd_ms"] = std::sqrt(var / static_cast<double>(dt.size()));
    state.counters["worst_dev_ms"] = worst;
  }
}
BENCHMARK(BM_SetpointStream)->Iterations(1)->Unit(benchmark::kSecond);

void BM_KeyToSelection(benchmark::State& state) {
  SystemClock clock;
  GcsConfig config;
  GroundStation gs{config, clock};
  protocol::Encoder enc{255, 190};
  std::size_t bytes = 0;
  gs.set_sink([&](const protocol::Message& m, link::Priority) { bytes += enc.encode(m).size; });
  ConsoleController c{48, 0.5, std::chrono::milliseconds{250}};
  const std::optional<ShownFrame> shown = ShownFrame{1234, 640, 480};
  for (auto _ : state) {
    (void)c.on_key({Key::character, 's'}, shown, clock.now());
    state.PauseTiming();
    state.ResumeTiming();
    for (const auto& a : c.on_key({Key::enter, 0}, shown, clock.now())) {
      const auto& s = std::get<action::Select>(a);
      gs.select(s.frame_id, s.box, s.frame_w, s.frame_h);
    }
  }
  benchmark::DoNotOptimize(bytes);
}
BENCHMARK(BM_KeyToSelection)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
