// The event loop on the real clock, with real fds. Timing is only ever checked as a lower bound.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/event_loop.hpp"
#include "skytrack/test/event_loop.hpp"
#include "skytrack/test/udp.hpp"

using namespace std::chrono_literals;
using skytrack::test::loopback_udp_pair;
using skytrack::test::make_event_loop;

namespace skytrack::link {

TEST(EventLoop, ReadableFdsCallBackAndTimersStopTheLoop) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  const auto p = loopback_udp_pair();
  std::vector<std::uint8_t> got;
  ASSERT_TRUE(loop->watch(p.rx->fd(), IoEvents::readable, [&](IoEvents ev) {
    EXPECT_TRUE(any(ev, IoEvents::readable));
    std::vector<std::uint8_t> buf(100);
    auto n = p.rx->read(buf);
    ASSERT_TRUE(n);
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(*n));
    loop->stop();
  }));
  loop->call_after(20ms, [&] {
    const std::vector<std::uint8_t> hello{7, 8, 9};
    ASSERT_TRUE(p.tx->write(hello));
  });
  loop->call_after(30s, [&] { loop->stop(); });  // a safety net, never the expected path
  loop->run();
  EXPECT_EQ(got, (std::vector<std::uint8_t>{7, 8, 9}));
  loop->unwatch(p.rx->fd());
}

TEST(EventLoop, TimersFireNoEarlierThanAskedAndPeriodicOnesRepeat) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  const auto start = clock.now();
  skytrack::MonoTime one_shot_at{};
  int ticks = 0;
  loop->call_after(50ms, [&] { one_shot_at = clock.now(); });
  const auto periodic = loop->call_every(10ms, [&] {
    if (++ticks == 5) loop->stop();
  });
  loop->call_after(30s, [&] { loop->stop(); });
  loop->run();
  loop->cancel(periodic);
  EXPECT_EQ(ticks, 5);
  EXPECT_GE(clock.now() - start, 50ms);  // five 10 ms periods
  if (one_shot_at != skytrack::MonoTime{}) {
    EXPECT_GE(one_shot_at - start, 50ms);
  }
}

TEST(EventLoop, StopAndPostWorkFromAnotherThread) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  std::atomic<int> posted_ran{0};
  std::thread::id ran_on;
  std::thread other{[&] {
    std::this_thread::sleep_for(20ms);
    for (int i = 0; i < 100; ++i) {
      loop->post([&] {
        ran_on = std::this_thread::get_id();
        ++posted_ran;
      });
    }
    loop->post([&] { loop->stop(); });
  }};
  loop->call_after(30s, [&] { loop->stop(); });
  loop->run();
  other.join();
  EXPECT_EQ(posted_ran.load(), 100);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST(EventLoop, RunForReturnsAfterItsDuration) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  const auto start = clock.now();
  loop->run_for(100ms);
  EXPECT_GE(clock.now() - start, 100ms);
}

TEST(EventLoop, StopFromAThreadWakesAnIdleLoop) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  std::thread stopper{[&] {
    std::this_thread::sleep_for(50ms);
    loop->stop();
  }};
  loop->call_after(60s, [] {});  // nothing else would wake it for a minute
  const auto start = clock.now();
  loop->run();
  stopper.join();
  EXPECT_LT(clock.now() - start, 60s);
}

TEST(EventLoop, ACallbackMayUnwatchItsOwnFd) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  const auto p = loopback_udp_pair();
  int calls = 0;
  ASSERT_TRUE(loop->watch(p.rx->fd(), IoEvents::readable, [&](IoEvents) {
    ++calls;
    loop->unwatch(p.rx->fd());
  }));
  const std::vector<std::uint8_t> data{1};
  ASSERT_TRUE(p.tx->write(data));
  loop->run_for(200ms);  // the datagram stays unread: a level-triggered fd would fire again if still watched
  EXPECT_EQ(calls, 1);
}

TEST(SignalWatcher, DeliversSignalsAsLoopCallbacks) {
  SystemClock clock;
  auto loop = make_event_loop(clock);
  int got = 0;
  auto watcher = SignalWatcher::create(*loop, {SIGUSR2}, [&](int sig) {
    got = sig;
    loop->stop();
  });
  ASSERT_TRUE(watcher) << watcher.error().message();
  loop->call_after(10ms, [] { ::raise(SIGUSR2); });
  loop->call_after(30s, [&] { loop->stop(); });
  loop->run();
  EXPECT_EQ(got, SIGUSR2);
}

}  // namespace skytrack::link
