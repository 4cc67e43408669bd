// bench_sim: what rendering one 640x480 simulated frame costs, so the payload's frame budget
// (33 ms at 30 fps) can be checked with the sim running on the same cores.
//   build-X/bin/bench_sim --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <skytrack/camera/camera.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/sim/simulator.hpp>

namespace {

using skytrack::sim::SimConfig;
using skytrack::sim::Simulator;

Simulator make(const SimConfig& c) {
  auto sim = Simulator::create(c);
  if (!sim) std::abort();
  return std::move(*sim);
}

// Renders consecutive frames with the camera following the target, as in a closed loop.
void run(benchmark::State& state, const SimConfig& c) {
  const Simulator sim = make(c);
  std::uint64_t n = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(n) / c.camera.fps;
    auto r = sim.render(n, t, sim.centring_angles(t));
    benchmark::DoNotOptimize(r.image.data);
    ++n;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderDefault(benchmark::State& state) { run(state, skytrack::sim::default_sim_config()); }

void BM_RenderNoEffects(benchmark::State& state) {
  SimConfig c = skytrack::sim::default_sim_config();
  c.effects.noise_sigma = 0;
  c.effects.illumination.gain_amplitude = 0;
  run(state, c);
}

void BM_RenderAllEffects(benchmark::State& state) {
  SimConfig c = skytrack::sim::default_sim_config();
  c.effects.vibration.bursts = {{.start_s = 0.0, .duration_s = 1e6}};  // blur on every frame
  c.effects.occluders.resize(1);
  c.effects.occluders[0].window = {.start_s = 0.0, .duration_s = 1e6};
  c.decoys.resize(3);
  for (std::size_t i = 0; i < c.decoys.size(); ++i) c.decoys[i].x_m = 5.0 * static_cast<double>(i);
  run(state, c);
}

void BM_TruthOnly(benchmark::State& state) {
  const Simulator sim = make(skytrack::sim::default_sim_config());
  std::uint64_t n = 0;
  for (auto _ : state) {
    auto t = sim.truth(n, static_cast<double>(n) / 30.0, {0.01, -0.02});
    benchmark::DoNotOptimize(t.target_centre_px);
    ++n;
  }
}

void BM_SimCameraRead(benchmark::State& state) {
  skytrack::FakeClock clock;
  skytrack::camera::CameraOptions o;
  o.pacing = skytrack::camera::Pacing::fast;
  auto cam = skytrack::camera::open_camera("sim:", o, clock);
  if (!cam) std::abort();
  for (auto _ : state) {
    auto f = (*cam)->read();
    benchmark::DoNotOptimize(f->image.data);
  }
}

void BM_CreateDefaultWorld(benchmark::State& state) {
  for (auto _ : state) {
    auto sim = Simulator::create(skytrack::sim::default_sim_config());
    benchmark::DoNotOptimize(sim->ground_map().data);
  }
}

BENCHMARK(BM_RenderDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderNoEffects)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderAllEffects)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TruthOnly)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimCameraRead)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CreateDefaultWorld)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
