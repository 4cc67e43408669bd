#include <gtest/gtest.h>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/link_sender.hpp"

using namespace std::chrono_literals;
using skytrack::FakeClock;
using skytrack::link::BatchConfig;
using skytrack::link::DatagramBatcher;

namespace {
// A batcher for a 100-byte MTU that holds a frame 5 ms at most, on a fake clock.
class DatagramBatcherTest : public ::testing::Test {
 protected:
  // Adds a frame of n bytes, each `fill`; the datagrams that had to leave.
  std::vector<std::vector<std::uint8_t>> add(std::size_t n, std::uint8_t fill) {
    return b.add(std::vector<std::uint8_t>(n, fill), clock.now());
  }
  FakeClock clock;
  DatagramBatcher b{BatchConfig{100, 5ms}};
};
}  // namespace

TEST_F(DatagramBatcherTest, PacksSmallFramesUntilTheMtu) {
  EXPECT_TRUE(add(40, 1).empty());
  EXPECT_TRUE(add(40, 2).empty());
  const auto out = add(40, 3);  // 120 > 100: the first two leave together
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].size(), 80U);
  EXPECT_EQ(out[0][0], 1);
  EXPECT_EQ(out[0][79], 2);
  EXPECT_EQ(b.pending_bytes(), 40U);
}

TEST_F(DatagramBatcherTest, FlushesAtTheDeadlineOfTheOldestFrame) {
  (void)add(10, 1);
  clock.advance(3ms);
  (void)add(10, 2);
  ASSERT_TRUE(b.deadline());
  EXPECT_FALSE(b.flush_if_due(clock.now()));
  clock.advance(2ms);
  const auto d = b.flush_if_due(clock.now());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->size(), 20U);
  EXPECT_FALSE(b.deadline());
}

TEST_F(DatagramBatcherTest, AFrameAsLargeAsTheMtuGoesAloneAndWhole) {
  (void)add(10, 1);
  const auto out = add(150, 2);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].size(), 10U);
  EXPECT_EQ(out[1].size(), 150U);
  EXPECT_EQ(b.pending_bytes(), 0U);
}

TEST_F(DatagramBatcherTest, ExactlyFullIsSentAtOnce) {
  (void)add(50, 1);
  const auto out = add(50, 2);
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
