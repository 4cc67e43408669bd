// bench_gimbal: what one frame of gimbal work costs on the payload computer.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>
#include <vector>

#include <skytrack/gimbal/canopen_protocol.hpp>
#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/gimbal/faulhaber_protocol.hpp>
#include <skytrack/gimbal/sim_gimbal.hpp>

namespace {

using namespace skytrack;
using namespace skytrack::gimbal;

void BM_ControlLawTrackStep(benchmark::State& state) {
  Capabilities caps;
  caps.limits = {AxisLimits{-3, 3, 2, 10}, AxisLimits{-1.5, 0.5, 2, 10}};
  ControlLaw law{ControlParams{}, CameraModel{}, caps};
  MonoTime t{std::chrono::seconds{1}};
  Attitude att{0.1, -0.2, 0.05, 0.0, t, true};
  double x = 300.0;
  for (auto _ : state) {
    t += std::chrono::milliseconds{33};
    x = x > 400.0 ? 250.0 : x + 0.7;
    const TrackInput in{{x, 230.0}, PixelVelocity{12.0, -3.0}, t - std::chrono::milliseconds{40}, att};
    benchmark::DoNotOptimize(law.track(in, att, t));
  }
}
BENCHMARK(BM_ControlLawTrackStep);

void BM_ControlLawManualStep(benchmark::State& state) {
  ControlLaw law{ControlParams{}, CameraModel{}, Capabilities{}};
  MonoTime t{std::chrono::seconds{1}};
  const Attitude att{0.0, 0.0, 0.0, 0.0, t, true};
  for (auto _ : state) {
    t += std::chrono::milliseconds{20};
    benchmark::DoNotOptimize(law.manual({0.3, -0.2, t}, att, t));
  }
}
BENCHMARK(BM_ControlLawManualStep);

void BM_SimGimbalFrameStep(benchmark::State& state) {
  GimbalConfig cfg;
  MonoTime t{std::chrono::seconds{1}};
  SimGimbal sim{cfg, t};
  for (auto _ : state) {
    t += std::chrono::microseconds{33333};  // one 30 fps frame: 34 one-millisecond substeps
    (void)sim.command(Setpoint::rates(0.3, -0.1, t));
    sim.step(t);
    benchmark::DoNotOptimize(sim.attitude());
  }
}
BENCHMARK(BM_SimGimbalFrameStep);

void BM_FaulhaberEncodeAndParse(benchmark::State& state) {
  faulhaber::ReplyParser parser;
  std::vector<faulhaber::ReplyParser::Item> items;
  std::vector<std::uint8_t> out;
  const std::string reply = "OK\r\nOK\r\n-123456\r\n";
  for (auto _ : state) {
    out.clear();
    faulhaber::encode(1, faulhaber::Command::load_absolute, -123456, out);
    faulhaber::encode(1, faulhaber::Command::move, std::nullopt, out);
    faulhaber::encode(1, faulhaber::Command::position, std::nullopt, out);
    items.clear();
    parser.feed(std::span<const std::uint8_t>{reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size()}, items);
    benchmark::DoNotOptimize(faulhaber::parse_integer(items.back()->text));
  }
}
BENCHMARK(BM_FaulhaberEncodeAndParse);

void BM_CanopenSdoRoundTrip(benchmark::State& state) {
  std::int32_t target = 0;
  for (auto _ : state) {
    const can_frame req = canopen::make_sdo_download(3, {canopen::kTargetPosition, 0}, static_cast<std::uint32_t>(++target), 4);
    const auto server = canopen::parse_sdo_request(req);
    const can_frame ack = canopen::make_sdo_download_ack(3, server->address);
    benchmark::DoNotOptimize(canopen::parse_sdo_reply(ack));
  }
}
BENCHMARK(BM_CanopenSdoRoundTrip);

}  // namespace

BENCHMARK_MAIN();
