// Tracker costs, single thread. Run twice to compare allocators:
//   bench_tracking                 glibc defaults (matchTemplate's big buffers go back to the kernel per call)
//   bench_tracking --malloc=tuned  M_MMAP_THRESHOLD 32 MiB, M_TRIM_THRESHOLD 1 GiB (they stay)
#include <skytrack/tracking/detail/appearance.hpp>
#include <skytrack/tracking/detail/dcf.hpp>
#include <skytrack/tracking/detail/fhog.hpp>
#include <skytrack/tracking/detail/matching.hpp>
#include <skytrack/tracking/detail/scale_filter.hpp>
#include <skytrack/tracking/tracker.hpp>

#include <benchmark/benchmark.h>
#include <malloc.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <iostream>
#include <vector>

namespace {

using skytrack::tracking::Params;
using skytrack::tracking::Tracker;

cv::Mat ground(cv::Size size, std::uint32_t seed) {
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(), 2.5);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  cv::Mat out;
  noise.convertTo(out, CV_8U);
  return out;
}

// One 22x36 template (the paper's model-car patch) over windows of several sizes.
void BM_ZnccKernel(benchmark::State& state) {
  const cv::Size window(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const cv::Mat image = ground(window, 1);
  const cv::Mat templ = ground({22, 36}, 2);
  cv::Mat result(window.height - 35, window.width - 21, CV_32FC1);  // preallocated, reused
  for (auto _ : state) {
    skytrack::tracking::detail::zncc_map(image, templ, result);
    benchmark::DoNotOptimize(result.data);
  }
}
BENCHMARK(BM_ZnccKernel)->Args({32, 46})->Args({100, 100})->Args({640, 480})->Unit(benchmark::kMillisecond);

// The warp-window search's inner step at the default preset's sizes (model template 38x27, a window of
// one target side of margin each way): the running template and the anchor scored over one window.
// Whole: two cv::matchTemplate calls. Blocks/2: 2x2 block ZNCC through BlockZncc (the templates' spectra
// made once, as while tracking; the window's once per window, then one inverse DFT per block).
struct WindowScore {
  cv::Mat window = ground({114, 103}, 4);
  cv::Mat t0 = ground({38, 27}, 5);
  cv::Mat t1 = ground({38, 27}, 6);
  cv::Mat r0{103 - 26, 114 - 37, CV_32FC1};
  cv::Mat r1{103 - 26, 114 - 37, CV_32FC1};
};

void BM_WindowScoreWhole(benchmark::State& state) {
  auto [window, t0, t1, r0, r1] = WindowScore{};
  for (auto _ : state) {
    skytrack::tracking::detail::zncc_map(window, t0, r0);
    skytrack::tracking::detail::zncc_map(window, t1, r1);
    benchmark::DoNotOptimize(r1.data);
  }
}
BENCHMARK(BM_WindowScoreWhole)->Unit(benchmark::kMicrosecond);

void BM_WindowScoreBlocks(benchmark::State& state) {
  auto [window, t0, t1, r0, r1] = WindowScore{};
  skytrack::tracking::detail::BlockZncc z;
  z.configure(window.size(), t0.size(), static_cast<int>(state.range(0)));
  z.set_template(0, t0, 1);
  z.set_template(1, t1, 1);
  for (auto _ : state) {
    z.set_window(window);
    z.map(0, r0);
    z.map(1, r1);
    benchmark::DoNotOptimize(r1.data);
  }
}
BENCHMARK(BM_WindowScoreBlocks)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The whole-frame search's coarse step: 36 rotated copies of a 12x12 coarse template over one coarse
// frame (1280x720 and 640x480 frames at a quarter and a third). MatchTemplate: one cv::matchTemplate a copy
// (frame spectrum and integral images 36 times). Shared: BlockZncc with 36 slots, the copies' spectra made
// once (as while LOST, frame after frame), the frame's once, then one inverse DFT a copy.
struct CoarseBank {
  cv::Mat frame;
  std::vector<cv::Mat> bank;
  cv::Mat result;
  explicit CoarseBank(const benchmark::State& state)
      : frame(ground({static_cast<int>(state.range(0)), static_cast<int>(state.range(1))}, 7)),
        result(frame.rows - 11, frame.cols - 11, CV_32FC1) {
    const cv::Mat t = ground({12, 12}, 8);
    for (int i = 0; i < 36; ++i) {
      cv::Mat turned;
      cv::warpAffine(t, turned, cv::getRotationMatrix2D({5.5f, 5.5f}, 10.0 * i, 1.0), t.size());
      bank.push_back(turned);
    }
  }
};

void BM_CoarseBank36_MatchTemplate(benchmark::State& state) {
  CoarseBank b(state);
  for (auto _ : state) {
    for (const cv::Mat& t : b.bank) skytrack::tracking::detail::zncc_map(b.frame, t, b.result);
    benchmark::DoNotOptimize(b.result.data);
  }
}
BENCHMARK(BM_CoarseBank36_MatchTemplate)->Args({320, 180})->Args({213, 160})->Unit(benchmark::kMillisecond);

void BM_CoarseBank36_Shared(benchmark::State& state) {
  CoarseBank b(state);
  skytrack::tracking::detail::BlockZncc z;
  z.configure(b.frame.size(), {12, 12}, 1, 36);
  for (int i = 0; i < 36; ++i) z.set_template(i, b.bank[static_cast<std::size_t>(i)], 1);
  for (auto _ : state) {
    z.set_window(b.frame);
    for (int i = 0; i < 36; ++i) z.map(i, b.result);
    benchmark::DoNotOptimize(b.result.data);
  }
}
BENCHMARK(BM_CoarseBank36_Shared)->Args({320, 180})->Args({213, 160})->Unit(benchmark::kMillisecond);

// A 640x480 frame with the stored 22x36 template somewhere in it, turned by 130°: every update() right
// after init_from_template() is a whole-frame search with all 36 rotations.
struct RedetectScene {
  cv::Mat frame = ground({640, 480}, 3);
  cv::Mat patch;
  RedetectScene() {
    const cv::Mat original = frame.clone();
    patch = original(cv::Rect(400, 300, 22, 36)).clone();
    cv::Mat turned;
    cv::warpAffine(original, turned, cv::getRotationMatrix2D({410.5f, 317.5f}, 130.0, 1.0), frame.size());
    frame = turned;
  }
};

void run_redetect(benchmark::State& state, const Params& params) {
  static const RedetectScene scene;
  Tracker tracker(params);
  int found = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (!tracker.init_from_template(scene.patch, 0.0)) state.SkipWithError("init failed");
    state.ResumeTiming();
    const auto r = tracker.update(scene.frame, 1.0 / 30.0);
    found += r && r->found ? 1 : 0;
  }
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_Redetect36_PaperBruteForce(benchmark::State& state) { run_redetect(state, Params::paper()); }
BENCHMARK(BM_Redetect36_PaperBruteForce)->Unit(benchmark::kMillisecond)->Iterations(5);

// The default preset's coarse-to-fine search, on the same 22x36 template at full size (inner fraction 1,
// 792 px < model_area_px, so no resampling): only the search structure differs from the paper's.
void BM_Redetect36_Pyramid(benchmark::State& state) {
  Params p = Params::defaults();
  p.template_inner_fraction = 1.0;
  run_redetect(state, p);
}
BENCHMARK(BM_Redetect36_Pyramid)->Unit(benchmark::kMillisecond);

void BM_Redetect36_DefaultPreset(benchmark::State& state) { run_redetect(state, Params::defaults()); }
BENCHMARK(BM_Redetect36_DefaultPreset)->Unit(benchmark::kMillisecond);

// The payload while LOST: a target tracked on one ground, then frames of another ground without it; once
// LOST, every update() is a whole-frame search (the ZNCC bank's candidates, each verified by the filter)
// whose copies' spectra were made on the first of them. Frame sizes 640x480 and 1280x720, a 50x59 target;
// and a 12x14 one at 1280x720 (a far vehicle, or a scale gone small): its coarse frame is the whole frame,
// so the 36 copies are spread over several frames (search.cpp, kMaxCoarseWork).
void BM_UpdateWhileLost_Default(benchmark::State& state) {
  const cv::Size size(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const int box = static_cast<int>(state.range(2));
  const cv::Mat seen = ground(size, 3);
  const cv::Mat empty = ground(size, 9);
  Tracker tracker(Params::defaults());
  double t = 0.0;
  if (!tracker.init(seen, cv::Rect(400, 300, box, box * 59 / 50), t)) state.SkipWithError("init failed");
  for (int i = 0; i < 30; ++i) (void)tracker.update(seen, t += 1.0 / 30.0);
  bool lost = false;
  for (int i = 0; i < 300 && !lost; ++i) {
    const auto r = tracker.update(empty, t += 1.0 / 30.0);
    lost = r && r->state == skytrack::tracking::TrackState::Lost;
  }
  if (!lost) state.SkipWithError("never LOST");
  for (auto _ : state) benchmark::DoNotOptimize(tracker.update(empty, t += 1.0 / 30.0));
}
BENCHMARK(BM_UpdateWhileLost_Default)
    ->Args({640, 480, 50})
    ->Args({1280, 720, 50})
    ->Args({1280, 720, 12})
    ->Unit(benchmark::kMillisecond);

// update() per frame while tracking a 40x40 object moving 1.5 px a frame over ground of `size`.
void run_tracking(benchmark::State& state, const Params& params, cv::Size size = {640, 480}) {
  const cv::Mat base = ground(size, 4);
  const cv::Mat object = ground({40, 40}, 5);
  constexpr int kFrames = 120;
  std::vector<cv::Mat> frames;
  std::vector<cv::Point2d> centres;
  for (int i = 0; i < kFrames; ++i) {
    cv::Mat f = base.clone();
    const cv::Point tl(200 + (i * 3) / 2, 200 + i / 2);
    object.copyTo(f(cv::Rect(tl, object.size())));
    frames.push_back(f);
    centres.emplace_back(tl.x + 20.0, tl.y + 20.0);
  }
  Tracker tracker(params);
  int i = 0;
  double t = 0.0;
  int found = 0;
  for (auto _ : state) {
    if (i % kFrames == 0) {
      state.PauseTiming();
      if (!tracker.init(frames[0], cv::Rect(200, 200, 40, 40), t)) state.SkipWithError("init failed");
      i = 1;
      state.ResumeTiming();
    }
    t += 1.0 / 30.0;
    const auto r = tracker.update(frames[static_cast<std::size_t>(i++)], t);
    found += r && r->found ? 1 : 0;
  }
  state.counters["found"] = benchmark::Counter(found, benchmark::Counter::kAvgIterations);
}

void BM_UpdateTracking_Paper(benchmark::State& state) { run_tracking(state, Params::paper()); }
BENCHMARK(BM_UpdateTracking_Paper)->Unit(benchmark::kMillisecond);
void BM_UpdateTracking_Default(benchmark::State& state) {
  run_tracking(state, Params::defaults(), {static_cast<int>(state.range(0)), static_cast<int>(state.range(1))});
}
BENCHMARK(BM_UpdateTracking_Default)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);

// The default preset's pieces at its working sizes: a 150x150-area patch (40x36 cells of 4 px), 32
// channels (31 FHOG + grey), DSST's 33 scale samples of at most 512 px.
void BM_Fhog(benchmark::State& state) {
  const cv::Mat patch = ground({160, 144}, 7);
  skytrack::tracking::detail::Fhog fhog;
  skytrack::tracking::detail::FeatureMaps out;
  for (auto _ : state) {
    fhog.compute(patch, 4, out);
    benchmark::DoNotOptimize(out.front().data);
  }
}
BENCHMARK(BM_Fhog)->Unit(benchmark::kMicrosecond);

skytrack::tracking::detail::FeatureMaps random_features(cv::Size grid, std::uint32_t seed) {
  cv::RNG rng(seed);
  skytrack::tracking::detail::FeatureMaps x(32);
  for (cv::Mat& m : x) {
    m.create(grid, CV_32F);
    rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  }
  return x;
}

void BM_FilterTrain(benchmark::State& state) {
  skytrack::tracking::detail::CorrelationFilter f;
  f.configure({40, 36}, 1.2, 1e-3);
  const auto x = random_features({40, 36}, 8);
  f.train(x, 1.0);
  for (auto _ : state) f.train(x, 0.01);
}
BENCHMARK(BM_FilterTrain)->Unit(benchmark::kMicrosecond);

void BM_FilterRespond(benchmark::State& state) {
  skytrack::tracking::detail::CorrelationFilter f;
  f.configure({40, 36}, 1.2, 1e-3);
  f.train(random_features({40, 36}, 8), 1.0);
  const auto z = random_features({40, 36}, 9);
  cv::Mat response;
  for (auto _ : state) {
    f.respond(z, response);
    benchmark::DoNotOptimize(response.data);
  }
}
BENCHMARK(BM_FilterRespond)->Unit(benchmark::kMicrosecond);

void BM_ScaleEstimate(benchmark::State& state) {
  const cv::Mat frame = ground({640, 480}, 10);
  skytrack::tracking::detail::ScaleFilter s;
  skytrack::tracking::detail::ScaleFilterConfig c;
  c.scales = static_cast<int>(state.range(0));
  s.configure(c, {80, 60});
  s.train(frame, {320, 240}, 1.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(s.estimate(frame, {321, 240}, 1.0));
}
BENCHMARK(BM_ScaleEstimate)->Arg(17)->Arg(33)->Unit(benchmark::kMicrosecond);

void BM_AppearanceLocate(benchmark::State& state) {
  cv::Mat frame;
  cv::cvtColor(ground({1280, 720}, 11), frame, cv::COLOR_GRAY2BGR);
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const double side = static_cast<double>(state.range(0));
  skytrack::tracking::detail::Appearance a;
  a.init(frame, grey, {640, 360}, {side, side}, 1.0, {});
  for (auto _ : state) benchmark::DoNotOptimize(a.locate(frame, {642, 361}, 1.0).response.peak);
}
BENCHMARK(BM_AppearanceLocate)->Arg(12)->Arg(50)->Arg(300)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  bool tuned = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--malloc=tuned") == 0) {
      tuned = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  if (tuned) {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  }
  std::cout << "malloc: " << (tuned ? "tuned (mmap threshold 32 MiB, trim threshold 1 GiB)" : "glibc defaults") << "\n";
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
