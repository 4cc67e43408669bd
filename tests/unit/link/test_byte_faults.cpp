// skytrack-link's serial mode (framing: bytes) on fake time with fixed seeds (printed, STYLE.md 14):
// faults act on single bytes, so frames arrive cut, glued to the next one or with garbage inside.
#include <gtest/gtest.h>

#include <algorithm>

#include "direction_test.hpp"
#include "frames.hpp"
#include "skytrack/linkemu/byte_faults.hpp"
#include "skytrack/linkemu/emulator_config.hpp"
#include "skytrack/linkemu/fault_model.hpp"

namespace skytrack::link::emu {
namespace {

using test::v2_frame;

class ByteFaults : public test::DirectionTest {
 protected:
  ByteFaults() : DirectionTest{20261216} {}

  // Everything a Direction delivers, as one stream.
  std::vector<std::uint8_t> drain(Direction& d) const {
    std::vector<std::uint8_t> out;
    for (const auto& del : deliver_due(d)) out.insert(out.end(), del.bytes.begin(), del.bytes.end());
    return out;
  }
};

std::vector<std::uint8_t> numbered_bytes(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 31 + 7);
  return v;
}

// True when `sub` is `whole` with some bytes taken out (order kept, nothing added or repeated).
bool is_subsequence(const std::vector<std::uint8_t>& sub, const std::vector<std::uint8_t>& whole) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < whole.size() && j < sub.size(); ++i) j += whole[i] == sub[j] ? 1 : 0;
  return j == sub.size();
}

TEST_F(ByteFaults, RandomLossTakesSingleBytesOutOfTheMiddleOfFrames) {
  DirectionConfig c;
  c.loss.random_pct = 0.5;
  auto d = direction(c, Framing::bytes);
  std::vector<std::uint8_t> sent;
  for (int i = 0; i < 500; ++i) {
    const auto f = v2_frame(36, static_cast<std::uint8_t>(i));
    sent.insert(sent.end(), f.begin(), f.end());
    d.input(f, true, clock.now());
  }
  const auto got = drain(d);
  const auto& k = d.counters();
  EXPECT_EQ(k.frames_in, 500U);
  EXPECT_EQ(k.bytes_in, sent.size());
  EXPECT_EQ(got.size() + k.lost_bytes, sent.size());
  EXPECT_NEAR(static_cast<double>(k.lost_bytes) / static_cast<double>(sent.size()), 0.005, 0.0015);
  EXPECT_TRUE(is_subsequence(got, sent)) << "order kept, nothing added";
  // A 48-byte frame loses a byte with 1 - 0.995^48 = 21 %: frames are cut, not dropped whole.
  EXPECT_NEAR(static_cast<double>(k.damaged_frames) / 500.0, 0.21, 0.06);
  EXPECT_EQ(k.frames_delivered, 500U - k.damaged_frames);
  const auto runs = k.dropped_units[static_cast<std::size_t>(DropReason::random_loss)];
  EXPECT_LE(runs, k.lost_bytes);
  EXPECT_GE(static_cast<double>(runs), 0.95 * static_cast<double>(k.lost_bytes)) << "at 0.5 % single bytes go, rarely two in a row";
}

TEST_F(ByteFaults, BurstsLoseRunsOfBytesAtTheGilbertElliottRate) {
  DirectionConfig c;
  c.loss.burst.good_to_bad_pct = 0.2;
  c.loss.burst.bad_to_good_pct = 5;  // mean run 20 bytes
  c.loss.burst.loss_in_bad_pct = 100;
  Dice dice = seeded_dice();
  bool bad = false;
  const auto in = numbered_bytes(400000);
  const auto r = apply_byte_faults(in, c, dice, bad);
  EXPECT_EQ(r.random_bytes, 0U);
  EXPECT_EQ(r.bytes.size() + r.burst_bytes, in.size());
  // Stationary bad share 0.2 / 5.2; mean run 1 / 0.05 = 20 bytes.
  EXPECT_NEAR(static_cast<double>(r.burst_bytes) / static_cast<double>(in.size()), 0.2 / 5.2, 0.006);
  ASSERT_GT(r.burst_runs, 0U);
  EXPECT_NEAR(static_cast<double>(r.burst_bytes) / static_cast<double>(r.burst_runs), 20.0, 2.5);
}

TEST_F(ByteFaults, CorruptionChangesAndInsertionAddsSingleBytes) {
  DirectionConfig c;
  c.corrupt_pct = 1;
  Dice dice = seeded_dice();
  bool bad = false;
  const auto in = numbered_bytes(100000);
  const auto changed = apply_byte_faults(in, c, dice, bad);
  ASSERT_EQ(changed.bytes.size(), in.size());
  std::uint64_t differ = 0;
  for (std::size_t i = 0; i < in.size(); ++i) differ += in[i] != changed.bytes[i] ? 1 : 0;
  EXPECT_EQ(differ, changed.corrupted);
  EXPECT_NEAR(static_cast<double>(differ) / 1e5, 0.01, 0.002);

  DirectionConfig ic;
  ic.insert_pct = 1;
  const auto added = apply_byte_faults(in, ic, dice, bad);
  EXPECT_EQ(added.bytes.size(), in.size() + added.inserted);
  EXPECT_NEAR(static_cast<double>(added.inserted) / 1e5, 0.01, 0.002);
  EXPECT_TRUE(is_subsequence(in, added.bytes)) << "the original bytes all still there, in order";
}

TEST_F(ByteFaults, TheSameSeedReplaysTheSameDamage) {
  DirectionConfig c;
  c.loss.random_pct = 1;
  c.corrupt_pct = 0.5;
  c.insert_pct = 0.5;
  auto run = [&](std::uint64_t seed) {
    Dice dice{seed};
    bool bad = false;
    return apply_byte_faults(numbered_bytes(5000), c, dice, bad).bytes;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST_F(ByteFaults, SerialModeRefusesDuplicationAndReorderingAndOnlyItInserts) {
  EmulatorConfig e;
  e.a = "udpin:127.0.0.1:14600";
  e.b = "udp:127.0.0.1:14601";
  e.framing = Framing::bytes;
  e.a_to_b.duplicate_pct = 1;
  e.b_to_a.reorder_pct = 1;
  std::vector<std::string> fields;
  for (const auto& err : e.validate()) fields.push_back(err.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"a_to_b.duplicate_pct", "b_to_a.reorder_pct"}));

  EmulatorConfig frames = e;
  frames.framing = Framing::automatic;
  frames.a_to_b = frames.b_to_a = DirectionConfig{};
  frames.a_to_b.insert_pct = 1;
  fields.clear();
  for (const auto& err : frames.validate()) fields.push_back(err.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"a_to_b.insert_pct"}));
}

}  // namespace
}  // namespace skytrack::link::emu
