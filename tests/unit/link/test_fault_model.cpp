// The emulator's fault model on fake time with fixed seeds (printed, STYLE.md 14).
#include <gtest/gtest.h>

#include <map>

#include "direction_test.hpp"
#include "frames.hpp"
#include "skytrack/linkemu/fault_model.hpp"
#include "skytrack/shared/clock.hpp"

using namespace std::chrono_literals;

namespace skytrack::link::emu {
namespace {

using test::v2_frame;

struct Received {
  std::vector<std::uint8_t> bytes;
  MonoTime at;
};

class FaultModel : public test::DirectionTest {
 protected:
  FaultModel() : DirectionTest{20261214} {}

  // Feeds `count` frames (seq in payload byte 4 = index) `every` apart, collecting deliveries at 1 ms
  // steps until everything is out.
  std::vector<Received> run(Direction& d, int count, std::chrono::nanoseconds every, std::uint8_t payload_len = 20) {
    std::vector<Received> got;
    auto collect = [&] {
      for (auto& del : deliver_due(d)) got.push_back(Received{std::move(del.bytes), clock.now()});
    };
    MonoTime next_input = clock.now();
    int sent = 0;
    while (sent < count || d.next_event()) {
      if (sent < count && clock.now() >= next_input) {
        d.input(v2_frame(payload_len, static_cast<std::uint8_t>(sent)), true, clock.now());
        ++sent;
        next_input += every;
        continue;
      }
      collect();
      clock.advance(every > 0ns && every < 1ms ? every : std::chrono::nanoseconds{1ms});
    }
    collect();
    return got;
  }
};

std::uint64_t dropped(const Direction& d, DropReason r) { return d.counters().dropped_units[static_cast<std::size_t>(r)]; }

TEST_F(FaultModel, AllOffDeliversEveryFrameWholeInOrderAtOnce) {
  auto d = direction(DirectionConfig{});
  const auto f = v2_frame(30, 1);
  d.input(f, false, clock.now());
  const auto out = d.take_due(clock.now());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].bytes, f);
  EXPECT_EQ(out[0].frames, 1U);
  EXPECT_EQ(d.counters().frames_in, 1U);
}

TEST_F(FaultModel, RandomLossFractionIsNearTheConfiguredOne) {
  DirectionConfig c;
  c.loss.random_pct = 20;
  auto d = direction(c);
  const int n = 20000;
  for (int i = 0; i < n; ++i) d.input(v2_frame(10, static_cast<std::uint8_t>(i)), true, clock.now());
  const double lost = static_cast<double>(dropped(d, DropReason::random_loss)) / n;
  EXPECT_NEAR(lost, 0.20, 0.015);
  EXPECT_EQ(d.counters().frames_in, static_cast<std::uint64_t>(n));
}

TEST_F(FaultModel, BurstLossComesInRunsAtTheGilbertElliottRate) {
  DirectionConfig c;
  c.loss.burst.good_to_bad_pct = 2;
  c.loss.burst.bad_to_good_pct = 25;
  c.loss.burst.loss_in_bad_pct = 100;
  auto d = direction(c);
  const int n = 50000;
  std::vector<bool> lost;
  for (int i = 0; i < n; ++i) {
    const auto before = dropped(d, DropReason::burst_loss);
    d.input(v2_frame(10, 0), true, clock.now());
    lost.push_back(dropped(d, DropReason::burst_loss) > before);
  }
  // Stationary bad-state share p_gb / (p_gb + p_bg) = 2 / 27; mean burst 1 / p_bg = 4 frames.
  const double fraction = static_cast<double>(dropped(d, DropReason::burst_loss)) / n;
  EXPECT_NEAR(fraction, 2.0 / 27.0, 0.012);
  int runs = 0;
  for (int i = 0; i < n; ++i) runs += (lost[static_cast<std::size_t>(i)] && (i == 0 || !lost[static_cast<std::size_t>(i - 1)])) ? 1 : 0;
  const double mean_run = static_cast<double>(dropped(d, DropReason::burst_loss)) / runs;
  EXPECT_NEAR(mean_run, 4.0, 0.6);
}

TEST_F(FaultModel, OutageWindowsDropExactlyWhatArrivesInThem) {
  DirectionConfig c;
  c.outages = {{1.0, 2.0}, {3.0, 3.5}};
  auto d = direction(c);
  const MonoTime start = clock.now();
  std::vector<int> delivered_ms;
  for (int ms = 0; ms < 5000; ms += 10) {
    d.input(v2_frame(10, 0), true, start + std::chrono::milliseconds{ms});
    for (auto& del : d.take_due(start + std::chrono::milliseconds{ms})) {
      d.delivered(del);
      delivered_ms.push_back(ms);
    }
  }
  EXPECT_EQ(dropped(d, DropReason::outage), 150U);  // 100 in [1, 2) s and 50 in [3, 3.5) s
  EXPECT_EQ(delivered_ms.size(), 350U);
  for (const int ms : delivered_ms) {
    EXPECT_FALSE((ms >= 1000 && ms < 2000) || (ms >= 3000 && ms < 3500)) << ms;
  }
  // Traffic resumes at the first instant after each window.
  EXPECT_NE(std::find(delivered_ms.begin(), delivered_ms.end(), 2000), delivered_ms.end());
  EXPECT_NE(std::find(delivered_ms.begin(), delivered_ms.end(), 3500), delivered_ms.end());
}

TEST_F(FaultModel, BitRateSerialisesBytesAtTenBitsEach) {
  DirectionConfig c;
  c.rate_bps = 57600;
  auto d = direction(c);
  const MonoTime start = clock.now();
  const auto got = run(d, 100, 0ns, 36);  // 100 frames of 48 bytes offered at once
  ASSERT_EQ(got.size(), 100U);
  // Frame k is out when (k + 1) * 48 bytes * 10 bits have crossed at 57600 bit/s.
  for (std::size_t k = 0; k < got.size(); ++k) {
    const double ideal_s = static_cast<double>((k + 1) * 48 * 10) / 57600.0;
    const double at_s = skytrack::seconds_between(start, got[k].at);
    EXPECT_GE(at_s, ideal_s - 1e-9) << k;
    EXPECT_LT(at_s, ideal_s + 0.0011) << k;  // 1 ms collection steps
  }
}

TEST_F(FaultModel, LatencyAndJitterDelayButKeepOrder) {
  DirectionConfig c;
  c.latency_ms = 100;
  c.jitter_ms = 50;
  auto d = direction(c);
  const MonoTime start = clock.now();
  const auto got = run(d, 200, 5ms);
  ASSERT_EQ(got.size(), 200U);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].bytes[4], static_cast<std::uint8_t>(k));
    const double sent_s = 0.005 * static_cast<double>(k);
    const double delay_s = skytrack::seconds_between(start, got[k].at) - sent_s;
    EXPECT_GE(delay_s, 0.100 - 1e-9);
    EXPECT_LE(delay_s, 0.151 + 0.005);  // jitter, plus waiting behind an earlier jittered frame
  }
}

TEST_F(FaultModel, DuplicatesAreCountedAndDelivered) {
  DirectionConfig c;
  c.duplicate_pct = 10;
  auto d = direction(c);
  const auto got = run(d, 5000, 1ms);
  const auto dup = d.counters().duplicated;
  EXPECT_NEAR(static_cast<double>(dup) / 5000.0, 0.10, 0.015);
  EXPECT_EQ(got.size(), 5000U + dup);
}

TEST_F(FaultModel, ReorderingSwapsNeighboursAsOftenAsCounted) {
  DirectionConfig c;
  c.reorder_pct = 10;
  auto d = direction(c);
  const auto got = run(d, 5000, 1ms);
  ASSERT_EQ(got.size(), 5000U);
  std::uint64_t inversions = 0;
  for (std::size_t k = 1; k < got.size(); ++k) {
    inversions += static_cast<std::uint8_t>(got[k].bytes[4] - got[k - 1].bytes[4]) > 128 ? 1 : 0;
  }
  EXPECT_EQ(inversions, d.counters().reordered);
  EXPECT_NEAR(static_cast<double>(d.counters().reordered) / 5000.0, 0.10 * 0.9, 0.02);
}

TEST_F(FaultModel, CorruptionChangesExactlyOneByte) {
  DirectionConfig c;
  c.corrupt_pct = 100;
  auto d = direction(c);
  const auto got = run(d, 500, 1ms);
  ASSERT_EQ(got.size(), 500U);
  EXPECT_EQ(d.counters().corrupted, 500U);
  for (std::size_t k = 0; k < got.size(); ++k) {
    const auto original = v2_frame(20, static_cast<std::uint8_t>(k));
    ASSERT_EQ(got[k].bytes.size(), original.size());
    int differing = 0;
    for (std::size_t i = 0; i < original.size(); ++i) differing += got[k].bytes[i] != original[i] ? 1 : 0;
    EXPECT_EQ(differing, 1) << k;
  }
}

TEST_F(FaultModel, MemoryStaysBoundedUnderOverload) {
  DirectionConfig c;
  c.rate_bps = 1000;
  c.queue_limit_bytes = 1000;
  auto d = direction(c);
  for (int i = 0; i < 10000; ++i) d.input(v2_frame(38, 0), true, clock.now());  // 500 kB at once
  EXPECT_LE(d.counters().queued_bytes, 1000U);
  EXPECT_LE(d.counters().queue_high_water_bytes, 1000U);
  EXPECT_EQ(dropped(d, DropReason::queue_full), 10000U - d.counters().queued_units);
}

TEST_F(FaultModel, PollingDeliversOnlyAtPollTicks) {
  DirectionConfig c;
  c.poll_interval_ms = 50;
  auto d = direction(c);
  const MonoTime start = clock.now();
  const auto got = run(d, 100, 3ms);
  ASSERT_EQ(got.size(), 100U);
  std::map<long, int> per_tick;
  for (const auto& r : got) {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(r.at - start).count();
    EXPECT_EQ(ms % 50, 0) << ms;
    ++per_tick[ms];
  }
  int biggest = 0;
  for (const auto& [ms, n] : per_tick) biggest = std::max(biggest, n);
  EXPECT_GE(biggest, 16);  // a burst of ~16 frames per 50 ms poll
}

TEST_F(FaultModel, MtuGroupsFramesIntoWritesNoLargerThanIt) {
  DirectionConfig c;
  c.mtu_bytes = 100;
  auto d = direction(c);
  for (int i = 0; i < 10; ++i) d.input(v2_frame(20, static_cast<std::uint8_t>(i)), false, clock.now());  // 32 B each
  const auto out = d.take_due(clock.now());
  std::size_t total = 0;
  std::uint64_t frames = 0;
  for (const auto& w : out) {
    EXPECT_LE(w.bytes.size(), 100U);
    total += w.bytes.size();
    frames += w.frames;
  }
  EXPECT_EQ(out.size(), 4U);  // 3 + 3 + 3 + 1 frames
  EXPECT_EQ(total, 320U);
  EXPECT_EQ(frames, 10U);
}

TEST_F(FaultModel, RawFramingTreatsEachReadAsOneUnit) {
  DirectionConfig c;
  c.loss.random_pct = 50;
  auto d = direction(c, Framing::raw);
  std::vector<std::uint8_t> two_frames = v2_frame(10, 1);
  const auto second = v2_frame(10, 2);
  two_frames.insert(two_frames.end(), second.begin(), second.end());
  for (int i = 0; i < 100; ++i) d.input(two_frames, true, clock.now());
  EXPECT_EQ(d.counters().units_in, 100U);
  EXPECT_EQ(d.counters().frames_in, 0U);
}

TEST_F(FaultModel, TheSameSeedReplaysTheSameLosses) {
  DirectionConfig c;
  c.loss.random_pct = 30;
  c.duplicate_pct = 5;
  auto pattern = [&](std::uint64_t seed) {
    Direction d{c, Framing::automatic, seed, clock.now()};
    std::vector<std::size_t> out;
    for (int i = 0; i < 300; ++i) {
      d.input(v2_frame(10, static_cast<std::uint8_t>(i)), true, clock.now());
      out.push_back(d.take_due(clock.now()).size());
    }
    return out;
  };
  EXPECT_EQ(pattern(1), pattern(1));
  EXPECT_NE(pattern(1), pattern(2));
}

TEST_F(FaultModel, ValidateNamesEveryBadField) {
  DirectionConfig c;
  c.rate_bps = -1;
  c.bits_per_byte = 20;
  c.latency_ms = -5;
  c.jitter_ms = -1;
  c.loss.random_pct = 101;
  c.loss.burst.good_to_bad_pct = -1;
  c.loss.burst.bad_to_good_pct = 200;
  c.loss.burst.loss_in_bad_pct = 101;
  c.loss.burst.loss_in_good_pct = -3;
  c.duplicate_pct = 100.5;
  c.reorder_pct = -1;
  c.reorder_max_hold_ms = -1;
  c.corrupt_pct = 1000;
  c.outages = {{-1, 5}, {5, 4}};
  c.mtu_bytes = 3;
  c.poll_interval_ms = -2;
  c.queue_limit_bytes = 10;
  std::vector<std::string> fields;
  for (const auto& e : c.validate()) fields.push_back(e.field);
  const std::vector<std::string> expected{
      "rate_bps", "bits_per_byte", "latency_ms", "jitter_ms", "loss.random_pct", "loss.burst.good_to_bad_pct",
      "loss.burst.bad_to_good_pct", "loss.burst.loss_in_bad_pct", "loss.burst.loss_in_good_pct", "duplicate_pct",
      "reorder_pct", "reorder_max_hold_ms", "corrupt_pct", "outages[0].start_s", "outages[1].end_s", "mtu_bytes",
      "poll_interval_ms", "queue_limit_bytes"};
  EXPECT_EQ(fields, expected);
  EXPECT_TRUE(DirectionConfig{}.validate().empty());
}

}  // namespace
}  // namespace skytrack::link::emu
