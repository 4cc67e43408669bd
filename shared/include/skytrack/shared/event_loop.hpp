#pragma once
// The one event loop (STYLE.md 7): built in main, passed down by reference, no globals.
// epoll for fd readiness, one timerfd for the earliest timer, an eventfd for stop() and post().
//
// Timers are kept in the time of the injected Clock. With SystemClock, run() / run_for() sleep until
// the next timer or fd event. With FakeClock a test steps time itself: clock.advance(...), then
// run_once(0ns) fires whatever became due (the loop never waits in real time for fake time).
//
// Callbacks run on the thread calling run*(); they may watch/unwatch fds and add/cancel timers,
// including their own. Only post() and stop() may be called from other threads.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/transport.hpp"

namespace skytrack::link {

enum class IoEvents : std::uint32_t { none = 0, readable = 1, writable = 2, hangup = 4, error = 8 };
[[nodiscard]] constexpr IoEvents operator|(IoEvents a, IoEvents b) {
  return static_cast<IoEvents>(static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b));
}
[[nodiscard]] constexpr bool any(IoEvents set, IoEvents bits) {
  return (static_cast<std::uint32_t>(set) & static_cast<std::uint32_t>(bits)) != 0;
}

using IoCallback = std::function<void(IoEvents)>;
using TimerCallback = std::function<void()>;

struct TimerId {
  std::uint64_t value = 0;  // 0 = no timer
  friend bool operator==(TimerId, TimerId) = default;
};

class EventLoop {
 public:
  [[nodiscard]] static expected<std::unique_ptr<EventLoop>, LinkError> create(const Clock& clock);
  ~EventLoop();
  EventLoop(const EventLoop&) = delete;
  EventLoop& operator=(const EventLoop&) = delete;

  // Calls `callback` with the events that happened whenever `fd` is ready for `interest`
  // (hangup and error are always reported). One callback per fd.
  [[nodiscard]] expected<void, LinkError> watch(int fd, IoEvents interest, IoCallback callback);
  [[nodiscard]] expected<void, LinkError> set_interest(int fd, IoEvents interest);
  void unwatch(int fd);

  // One-shot timers at a clock time or after a delay; periodic timers first fire one period from now.
  TimerId call_at(MonoTime when, TimerCallback callback);
  TimerId call_after(std::chrono::nanoseconds delay, TimerCallback callback);
  TimerId call_every(std::chrono::nanoseconds period, TimerCallback callback);
  // False when the timer already fired (one-shot) or was cancelled.
  bool cancel(TimerId id);
  [[nodiscard]] std::size_t timer_count() const { return timers_.size(); }

  // Thread-safe: run `work` on the loop thread at its next turn.
  void post(std::function<void()> work);
  // Thread-safe: make run()/run_for() return after the callback running now.
  void stop();
  [[nodiscard]] bool stop_requested() const { return stop_.load(); }

  // Runs until stop(). Clears a previous stop request on entry.
  void run();
  // Runs until stop() or until the clock has advanced by `duration` (real clocks only).
  void run_for(std::chrono::nanoseconds duration);
  // Waits at most `max_wait` (0 = poll) for one batch of events, dispatches it and any due timers.
  // Returns the number of callbacks run.
  std::size_t run_once(std::chrono::nanoseconds max_wait);

  [[nodiscard]] MonoTime now() const { return clock_.now(); }
  [[nodiscard]] const Clock& clock() const { return clock_; }

 private:
  struct Watcher {
    IoCallback callback;
    std::uint32_t generation = 0;
  };
  struct Timer {
    TimerCallback callback;
    MonoTime when;
    std::chrono::nanoseconds period{0};  // 0 = one-shot
  };

  EventLoop(const Clock& clock, int epoll_fd, int timer_fd, int wake_fd);
  std::size_t fire_due_timers();
  std::size_t run_posted();
  void arm_timerfd();
  void wake();

  const Clock& clock_;
  int epoll_fd_;
  int timer_fd_;
  int wake_fd_;
  std::unordered_map<int, std::shared_ptr<Watcher>> watchers_;
  std::uint32_t next_generation_ = 1;
  std::map<std::pair<MonoTime, std::uint64_t>, std::uint64_t> timer_order_;  // (when, id) -> id
  std::unordered_map<std::uint64_t, Timer> timers_;
  std::uint64_t next_timer_id_ = 1;
  std::atomic<bool> stop_{false};
  std::mutex posted_mutex_;
  std::vector<std::function<void()>> posted_;
};

// Turns signals into loop callbacks through a signalfd (no handler, no global flag). The signals are
// blocked in the calling thread; create it in main before starting any thread so they inherit the mask.
class SignalWatcher {
 public:
  [[nodiscard]] static expected<std::unique_ptr<SignalWatcher>, LinkError> create(
      EventLoop& loop, std::initializer_list<int> signals, std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  SignalWatcher(EventLoop& loop, int fd) : loop_{loop}, fd_{fd} {}
  EventLoop& loop_;
  int fd_;
};

}  // namespace skytrack::link
