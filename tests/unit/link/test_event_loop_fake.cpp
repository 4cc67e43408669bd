// The event loop's timers on a FakeClock: time moves only when the test says so.
#include <gtest/gtest.h>

#include <vector>

#include "skytrack/shared/clock.hpp"
#include "skytrack/test/event_loop.hpp"

using namespace std::chrono_literals;
using skytrack::FakeClock;
using skytrack::test::make_event_loop;

TEST(EventLoopFakeClock, OneShotTimersFireInTimeOrderWhenDue) {
  FakeClock clock;
  auto loop = make_event_loop(clock);
  std::vector<int> fired;
  loop->call_after(30ms, [&] { fired.push_back(30); });
  loop->call_after(10ms, [&] { fired.push_back(10); });
  loop->call_after(20ms, [&] { fired.push_back(20); });
  loop->run_once(0ns);
  EXPECT_TRUE(fired.empty());
  clock.advance(15ms);
  loop->run_once(0ns);
  EXPECT_EQ(fired, (std::vector<int>{10}));
  clock.advance(100ms);
  loop->run_once(0ns);
  EXPECT_EQ(fired, (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(loop->timer_count(), 0U);
}

TEST(EventLoopFakeClock, PeriodicTimerTicksEveryPeriodAndCanBeCancelled) {
  FakeClock clock;
  auto loop = make_event_loop(clock);
  int ticks = 0;
  const auto id = loop->call_every(10ms, [&] { ++ticks; });
  for (int i = 0; i < 50; ++i) {
    clock.advance(1ms);
    loop->run_once(0ns);
  }
  EXPECT_EQ(ticks, 5);
  EXPECT_TRUE(loop->cancel(id));
  clock.advance(100ms);
  loop->run_once(0ns);
  EXPECT_EQ(ticks, 5);
  EXPECT_FALSE(loop->cancel(id));
}

TEST(EventLoopFakeClock, ATimerMayCancelAnotherDueInTheSamePass) {
  FakeClock clock;
  auto loop = make_event_loop(clock);
  bool second_ran = false;
  skytrack::link::TimerId second{};
  loop->call_after(1ms, [&] { loop->cancel(second); });
  second = loop->call_after(2ms, [&] { second_ran = true; });
  clock.advance(5ms);
  loop->run_once(0ns);
  EXPECT_FALSE(second_ran);
}

TEST(EventLoopFakeClock, ATimerReArmingForNowDoesNotSpin) {
  FakeClock clock;
  auto loop = make_event_loop(clock);
  int runs = 0;
  std::function<void()> again = [&] {
    ++runs;
    loop->call_at(clock.now(), again);
  };
  loop->call_at(clock.now(), again);
  loop->run_once(0ns);
  EXPECT_LE(runs, 2);
}
