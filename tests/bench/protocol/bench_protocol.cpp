// Protocol figures: StreamParser throughput on realistic mixed streams, encode rate, signing/verifying cost.
#include <benchmark/benchmark.h>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/signing.hpp>

#include <random>
#include <utility>
#include <vector>

namespace {

using namespace skytrack;
using namespace skytrack::protocol;
using Bytes = std::vector<std::uint8_t>;

void append(Bytes& out, const EncodedFrame& f) { out.insert(out.end(), f.span().begin(), f.span().end()); }

msg::SkytrackTrackerStatus tracker_status(std::uint32_t i) {
  msg::SkytrackTrackerStatus s;
  s.time_usec = 1767225600000000ULL + i * 100000ULL;
  s.frame_id = i;
  s.state = std::to_underlying(SkytrackTrackerState::TRACKING);
  s.x = 640.0F + static_cast<float>(i % 50);
  s.y = 360.0F;
  s.box_width = 36;
  s.box_height = 22;
  s.score = 0.95F;
  s.window_width = 120;
  s.window_height = 100;
  s.velocity_x = 3.0F;
  s.fps = 30;
  s.latency_ms = 35;
  s.mode = std::to_underlying(SkytrackMode::OPERATOR);
  return s;
}

// The downlink over UDP in one second: 10 Hz tracker status, 10 Hz gimbal attitude, 1 Hz heartbeats from two
// components, 2 sampled JPEG frames of ~6 kB (27 chunks each), a STATUSTEXT; `garbage` adds noise bursts.
Bytes downlink_stream(std::size_t seconds, bool garbage, Signer* signer) {
  Encoder camera{1, 100, signer};
  Encoder gimbal{1, 154, signer};
  std::mt19937 rng{7};
  Bytes out;
  for (std::size_t s = 0; s < seconds; ++s) {
    msg::Heartbeat hb;
    hb.type = std::to_underlying(MavType::CAMERA);
    hb.autopilot = std::to_underlying(MavAutopilot::INVALID);
    append(out, camera.encode(hb));
    hb.type = std::to_underlying(MavType::GIMBAL);
    append(out, gimbal.encode(hb));
    for (std::uint32_t k = 0; k < 10; ++k) {
      append(out, camera.encode(tracker_status(static_cast<std::uint32_t>(s * 10 + k))));
      msg::GimbalDeviceAttitudeStatus att;
      att.time_boot_ms = static_cast<std::uint32_t>(s * 1000 + k * 100);
      att.q = {0.99F, 0.01F, -0.1F, 0.05F};
      att.flags = std::to_underlying(GimbalDeviceFlags::YAW_LOCK);
      append(out, gimbal.encode(att));
    }
    for (int f = 0; f < 2; ++f) {
      for (std::uint16_t c = 0; c < 27; ++c) {
        msg::SkytrackFrameChunk chunk;
        chunk.frame_id = static_cast<std::uint32_t>(s * 2 + static_cast<std::size_t>(f));
        chunk.byte_count = 6000;
        chunk.chunk_index = c;
        chunk.chunk_count = 27;
        chunk.width = 640;
        chunk.height = 360;
        chunk.data_len = 230;
        for (auto& b : chunk.data) b = static_cast<std::uint8_t>(rng());
        append(out, camera.encode(chunk));
      }
    }
    msg::Statustext t;
    t.severity = std::to_underlying(MavSeverity::INFO);
    wire::set_text(t.text, "tracking");
    append(out, camera.encode(t));
    if (garbage) {
      for (int g = 0; g < 64; ++g) out.push_back(static_cast<std::uint8_t>(rng() % 3 == 0 ? magic_v2 : rng()));
    }
  }
  return out;
}

void parse(benchmark::State& state, const Bytes& stream, Verifier* verifier) {
  std::size_t frames = 0;
  for (auto _ : state) {
    StreamParser p;
    p.push(stream);
    while (auto f = p.next()) {
      if (verifier != nullptr) benchmark::DoNotOptimize(verifier->check(*f));
      benchmark::DoNotOptimize(f->payload[0]);
      ++frames;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

void BM_ParseDownlink(benchmark::State& state) {
  static const Bytes stream = downlink_stream(20, false, nullptr);
  parse(state, stream, nullptr);
}
BENCHMARK(BM_ParseDownlink);

void BM_ParseDownlinkWithGarbage(benchmark::State& state) {
  static const Bytes stream = downlink_stream(20, true, nullptr);
  parse(state, stream, nullptr);
}
BENCHMARK(BM_ParseDownlinkWithGarbage);

void BM_ParseAndVerifySignedDownlink(benchmark::State& state) {
  FakeClock clock;
  const auto key = SigningKey::from_passphrase("bench");
  auto signer = Signer::create(key, 1, clock);
  static const Bytes stream = downlink_stream(20, false, &*signer);
  for (auto _ : state) {
    state.PauseTiming();
    Verifier verifier{key, SigningPolicy::require_signed, clock};  // fresh replay state each pass
    state.ResumeTiming();
    StreamParser p;
    p.push(stream);
    while (auto f = p.next()) benchmark::DoNotOptimize(verifier.check(*f));
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_ParseAndVerifySignedDownlink);

// The slow uplink byte by byte, as a serial port delivers it.
void BM_ParseByteByByte(benchmark::State& state) {
  static const Bytes stream = downlink_stream(2, true, nullptr);
  for (auto _ : state) {
    StreamParser p;
    for (const auto b : stream) {
      p.push(std::span{&b, 1});
      while (auto f = p.next()) benchmark::DoNotOptimize(f->msgid);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(BM_ParseByteByByte);

template <class M>
void encode_rate(benchmark::State& state, const M& m, bool signed_frames) {
  FakeClock clock;
  auto signer = Signer::create(SigningKey::from_passphrase("bench"), 1, clock);
  Encoder enc{1, 100, signed_frames ? &*signer : nullptr};
  for (auto _ : state) benchmark::DoNotOptimize(enc.encode(m));
  state.SetItemsProcessed(state.iterations());
}

void BM_EncodeSetpoint(benchmark::State& state) {
  msg::GimbalManagerSetManualControl m;
  m.target_system = 1;
  m.target_component = std::to_underlying(MavComponent::GIMBAL);
  m.pitch_rate = 0.5F;
  m.yaw_rate = -0.25F;
  encode_rate(state, m, state.range(0) != 0);
}
BENCHMARK(BM_EncodeSetpoint)->Arg(0)->Arg(1)->ArgName("signed");

void BM_EncodeTrackerStatus(benchmark::State& state) { encode_rate(state, tracker_status(5), state.range(0) != 0); }
BENCHMARK(BM_EncodeTrackerStatus)->Arg(0)->Arg(1)->ArgName("signed");

void BM_EncodeTemplateChunk(benchmark::State& state) {
  msg::SkytrackTemplateChunk c;
  c.transfer_id = 1;
  c.data_len = 200;
  for (std::size_t i = 0; i < c.data.size(); ++i) c.data[i] = static_cast<std::uint8_t>(i + 1);
  encode_rate(state, c, state.range(0) != 0);
}
BENCHMARK(BM_EncodeTemplateChunk)->Arg(0)->Arg(1)->ArgName("signed");

}  // namespace
