#include <gtest/gtest.h>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/link_sender.hpp"

using namespace std::chrono_literals;
using skytrack::FakeClock;
using skytrack::link::BatchConfig;
using skytrack::link::DatagramBatcher;

namespace {
std::vector<std::uint8_t> frame(std::size_t n, std::uint8_t fill) { return std::vector<std::uint8_t>(n, fill); }
}  // namespace

TEST(DatagramBatcher, PacksSmallFramesUntilTheMtu) {
  FakeClock clock;
  DatagramBatcher b{BatchConfig{100, 5ms}};
  EXPECT_TRUE(b.add(frame(40, 1), clock.now()).empty());
  EXPECT_TRUE(b.add(frame(40, 2), clock.now()).empty());
  const auto out = b.add(frame(40, 3), clock.now());  // 120 > 100: the first two leave together
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].size(), 80U);
  EXPECT_EQ(out[0][0], 1);
  EXPECT_EQ(out[0][79], 2);
  EXPECT_EQ(b.pending_bytes(), 40U);
}

TEST(DatagramBatcher, FlushesAtTheDeadlineOfTheOldestFrame) {
  FakeClock clock;
  DatagramBatcher b{BatchConfig{100, 5ms}};
  (void)b.add(frame(10, 1), clock.now());
  clock.advance(3ms);
  (void)b.add(frame(10, 2), clock.now());
  ASSERT_TRUE(b.deadline());
  EXPECT_FALSE(b.flush_if_due(clock.now()));
  clock.advance(2ms);
  const auto d = b.flush_if_due(clock.now());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size(), 20U);
  EXPECT_FALSE(b.deadline());
}

TEST(DatagramBatcher, AFrameAsLargeAsTheMtuGoesAloneAndWhole) {
  FakeClock clock;
  DatagramBatcher b{BatchConfig{100, 5ms}};
  (void)b.add(frame(10, 1), clock.now());
  const auto out = b.add(frame(150, 2), clock.now());
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].size(), 10U);
  EXPECT_EQ(out[1].size(), 150U);
  EXPECT_EQ(b.pending_bytes(), 0U);
}

TEST(DatagramBatcher, ExactlyFullIsSentAtOnce) {
  FakeClock clock;
  DatagramBatcher b{BatchConfig{100, 5ms}};
  (void)b.add(frame(50, 1), clock.now());
  const auto out = b.add(frame(50, 2), clock.now());
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].size(), 100U);
}

TEST(DatagramBatcher, ValidateNamesBadFields) {
  BatchConfig c{8, -1ms};
  const auto errors = c.validate();
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_EQ(errors[0].field, "max_datagram_bytes");
  EXPECT_EQ(errors[1].field, "max_delay");
}
