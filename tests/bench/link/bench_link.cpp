// Emulator throughput and rate-limiter cost per frame, on fake time (no sleeping, no sockets), so
// the figures are the CPU cost of the logic itself.
//   build-*/bin/bench_link --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <vector>

#include "skytrack/linkemu/fault_model.hpp"
#include "skytrack/linkemu/frame_scanner.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/rate_limiter.hpp"

namespace {

std::vector<std::uint8_t> frame(std::uint8_t payload_len) {
  std::vector<std::uint8_t> f{0xFD, payload_len, 0, 0, 0, 1, 100, 0, 0, 0};
  f.resize(10 + payload_len + 2, 0x33);
  return f;
}

// Frames through one Direction with every fault on (the example config's kind), fed as a byte
// stream in 512-byte reads, drained on a 1 ms fake clock.
void BM_EmulatorDirectionAllFaults(benchmark::State& state) {
  skytrack::FakeClock clock;
  skytrack::link::emu::DirectionConfig c;
  c.latency_ms = 60;
  c.jitter_ms = 40;
  c.loss.random_pct = 2;
  c.loss.burst.good_to_bad_pct = 1;
  c.loss.burst.bad_to_good_pct = 30;
  c.duplicate_pct = 0.5;
  c.reorder_pct = 0.5;
  c.corrupt_pct = 0.2;
  c.poll_interval_ms = 50;
  c.queue_limit_bytes = 1 << 20;
  skytrack::link::emu::Direction d{c, skytrack::link::emu::Framing::automatic, 1, clock.now()};
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 64; ++i) {
    const auto f = frame(static_cast<std::uint8_t>(20 + i % 200));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (std::size_t off = 0; off < stream.size(); off += 512) {
      const std::size_t n = std::min<std::size_t>(512, stream.size() - off);
      d.input(std::span<const std::uint8_t>{stream}.subspan(off, n), false, clock.now());
    }
    clock.advance(std::chrono::milliseconds{1});
    for (auto& del : d.take_due(clock.now())) {
      d.delivered(del);
      benchmark::DoNotOptimize(del.bytes.data());
    }
    bytes += stream.size();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 64);
}
BENCHMARK(BM_EmulatorDirectionAllFaults);

void BM_FrameScanner(benchmark::State& state) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 256; ++i) {
    const auto f = frame(static_cast<std::uint8_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  skytrack::link::emu::FrameScanner s;
  std::vector<skytrack::link::emu::Chunk> out;
  for (auto _ : state) {
    out.clear();
    s.feed(stream, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_FrameScanner);

// One enqueue + pop per frame through the priority token bucket, mixed priorities.
void BM_RateLimiterPerFrame(benchmark::State& state) {
  skytrack::FakeClock clock;
  skytrack::link::RateLimiterConfig c;
  c.bits_per_second = 1e9;  // never the bottleneck: measure the bookkeeping
  skytrack::link::RateLimiter rl{c, clock.now()};
  const auto f = frame(23);  // a gimbal setpoint, 35 bytes on the wire
  std::uint64_t i = 0;
  for (auto _ : state) {
    const auto p = static_cast<skytrack::link::Priority>(i++ % 3);
    benchmark::DoNotOptimize(rl.enqueue(p, f));
    clock.advance(std::chrono::microseconds{1});
    auto out = rl.pop(clock.now());
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_RateLimiterPerFrame);

}  // namespace

BENCHMARK_MAIN();
