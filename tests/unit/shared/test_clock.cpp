#include <gtest/gtest.h>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"

using namespace std::chrono_literals;

TEST(FakeClock, MovesOnlyWhenAdvancedAndKeepsBothTimelinesTogether) {
  skytrack::FakeClock clock;
  const auto mono0 = clock.now();
  const auto wall0 = clock.wall_now();
  EXPECT_EQ(clock.now(), mono0);
  clock.advance(1500ms);
  EXPECT_DOUBLE_EQ(skytrack::seconds_between(mono0, clock.now()), 1.5);
  EXPECT_EQ(skytrack::to_unix_us(clock.wall_now()) - skytrack::to_unix_us(wall0), 1'500'000U);
}

TEST(Expected, CarriesAValueOrAnError) {
  auto half = [](int v) -> skytrack::expected<int, std::string> {
    if (v % 2 != 0) return skytrack::unexpected(std::string{"odd"});
    return v / 2;
  };
  ASSERT_TRUE(half(4).has_value());
  EXPECT_EQ(*half(4), 2);
  ASSERT_FALSE(half(3));
  EXPECT_EQ(half(3).error(), "odd");
}
