#include "skytrack/shared/event_loop.hpp"

#include <signal.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <utility>

namespace skytrack::link {
namespace {

// epoll data: generation in the high half, fd in the low half, so an event for an fd that was
// unwatched (and maybe re-watched) during the same batch is recognised as stale.
constexpr std::uint64_t pack(int fd, std::uint32_t generation) {
  return (static_cast<std::uint64_t>(generation) << 32) | static_cast<std::uint32_t>(fd);
}
constexpr std::uint64_t kTimerTag = pack(-1, 0);
constexpr std::uint64_t kWakeTag = pack(-2, 0);

std::uint32_t to_epoll(IoEvents interest) {
  std::uint32_t e = 0;
  if (any(interest, IoEvents::readable)) e |= EPOLLIN;
  if (any(interest, IoEvents::writable)) e |= EPOLLOUT;
  return e;
}

IoEvents from_epoll(std::uint32_t e) {
  IoEvents r = IoEvents::none;
  if ((e & EPOLLIN) != 0U) r = r | IoEvents::readable;
  if ((e & EPOLLOUT) != 0U) r = r | IoEvents::writable;
  if ((e & (EPOLLHUP | EPOLLRDHUP)) != 0U) r = r | IoEvents::hangup;
  if ((e & EPOLLERR) != 0U) r = r | IoEvents::error;
  return r;
}

void drain(int fd) {
  std::uint64_t value = 0;
  while (::read(fd, &value, sizeof value) > 0) {
  }
}

}  // namespace

expected<std::unique_ptr<EventLoop>, LinkError> EventLoop::create(const Clock& clock) {
  const int ep = ::epoll_create1(EPOLL_CLOEXEC);
  if (ep < 0) return unexpected(errno_error(LinkErrc::open_failed, "epoll_create1"));
  const int tfd = ::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
  const int efd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (tfd < 0 || efd < 0) {
    LinkError e = errno_error(LinkErrc::open_failed, "timerfd/eventfd");
    for (int fd : {ep, tfd, efd}) {
      if (fd >= 0) ::close(fd);
    }
    return unexpected(std::move(e));
  }
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u64 = kTimerTag;
  ::epoll_ctl(ep, EPOLL_CTL_ADD, tfd, &ev);
  ev.data.u64 = kWakeTag;
  ::epoll_ctl(ep, EPOLL_CTL_ADD, efd, &ev);
  return std::unique_ptr<EventLoop>{new EventLoop{clock, ep, tfd, efd}};
}

EventLoop::EventLoop(const Clock& clock, int epoll_fd, int timer_fd, int wake_fd)
    : clock_{clock}, epoll_fd_{epoll_fd}, timer_fd_{timer_fd}, wake_fd_{wake_fd} {}

EventLoop::~EventLoop() {
  ::close(wake_fd_);
  ::close(timer_fd_);
  ::close(epoll_fd_);
}

expected<void, LinkError> EventLoop::watch(int fd, IoEvents interest, IoCallback callback) {
  if (fd < 0) return unexpected(LinkError{LinkErrc::invalid_argument, 0, "watch: fd < 0"});
  if (watchers_.contains(fd)) return unexpected(LinkError{LinkErrc::invalid_argument, 0, "watch: fd already watched"});
  auto w = std::make_shared<Watcher>(Watcher{std::move(callback), next_generation_++});
  epoll_event ev{};
  ev.events = to_epoll(interest);
  ev.data.u64 = pack(fd, w->generation);
  if (::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) != 0) {
    return unexpected(errno_error(LinkErrc::configure_failed, "epoll_ctl add fd " + std::to_string(fd)));
  }
  watchers_.emplace(fd, std::move(w));
  return {};
}

expected<void, LinkError> EventLoop::set_interest(int fd, IoEvents interest) {
  const auto it = watchers_.find(fd);
  if (it == watchers_.end()) return unexpected(LinkError{LinkErrc::invalid_argument, 0, "set_interest: fd not watched"});
  epoll_event ev{};
  ev.events = to_epoll(interest);
  ev.data.u64 = pack(fd, it->second->generation);
  if (::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, fd, &ev) != 0) {
    return unexpected(errno_error(LinkErrc::configure_failed, "epoll_ctl mod fd " + std::to_string(fd)));
  }
  return {};
}

void EventLoop::unwatch(int fd) {
  if (watchers_.erase(fd) > 0) ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
}

TimerId EventLoop::call_at(MonoTime when, TimerCallback callback) {
  const std::uint64_t id = next_timer_id_++;
  timers_.emplace(id, Timer{std::move(callback), when, std::chrono::nanoseconds{0}});
  timer_order_.emplace(std::make_pair(when, id), id);
  arm_timerfd();
  return TimerId{id};
}

TimerId EventLoop::call_after(std::chrono::nanoseconds delay, TimerCallback callback) {
  return call_at(clock_.now() + delay, std::move(callback));
}

TimerId EventLoop::call_every(std::chrono::nanoseconds period, TimerCallback callback) {
  if (period <= std::chrono::nanoseconds{0}) period = std::chrono::nanoseconds{1};
  const TimerId id = call_at(clock_.now() + period, std::move(callback));
  timers_.at(id.value).period = period;
  return id;
}

bool EventLoop::cancel(TimerId id) {
  const auto it = timers_.find(id.value);
  if (it == timers_.end()) return false;
  timer_order_.erase(std::make_pair(it->second.when, id.value));
  timers_.erase(it);
  return true;
}

void EventLoop::post(std::function<void()> work) {
  {
    std::lock_guard lock{posted_mutex_};
    posted_.push_back(std::move(work));
  }
  wake();
}

void EventLoop::stop() {
  stop_.store(true);
  wake();
}

void EventLoop::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void EventLoop::arm_timerfd() {
  itimerspec spec{};
  if (!timer_order_.empty()) {
    auto delay = timer_order_.begin()->first.first - clock_.now();
    // A zero it_value disarms a timerfd, so a due timer is armed 1 ns ahead instead.
    if (delay <= std::chrono::nanoseconds{0}) delay = std::chrono::nanoseconds{1};
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(delay).count();
    spec.it_value.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
    spec.it_value.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  }
  ::timerfd_settime(timer_fd_, 0, &spec, nullptr);
}

std::size_t EventLoop::fire_due_timers() {
  std::size_t fired = 0;
  const MonoTime now = clock_.now();
  // Only timers due at entry fire in this pass, so a timer that re-arms itself for "now" cannot spin.
  std::vector<std::uint64_t> due;
  for (const auto& [key, id] : timer_order_) {
    if (key.first > now) break;
    due.push_back(id);
  }
  for (const std::uint64_t id : due) {
    auto it = timers_.find(id);
    if (it == timers_.end()) continue;  // cancelled by an earlier callback of this pass
    timer_order_.erase(std::make_pair(it->second.when, id));
    TimerCallback callback;
    if (it->second.period > std::chrono::nanoseconds{0}) {
      Timer& t = it->second;
      t.when += t.period;
      if (t.when <= now) t.when = now + t.period;  // fell behind: skip the missed ticks
      timer_order_.emplace(std::make_pair(t.when, id), id);
      callback = t.callback;  // a copy: the callback may cancel its own timer
    } else {
      callback = std::move(it->second.callback);
      timers_.erase(it);
    }
    callback();
    ++fired;
  }
  arm_timerfd();
  return fired;
}

std::size_t EventLoop::run_posted() {
  std::vector<std::function<void()>> work;
  {
    std::lock_guard lock{posted_mutex_};
    work.swap(posted_);
  }
  for (auto& w : work) w();
  return work.size();
}

std::size_t EventLoop::run_once(std::chrono::nanoseconds max_wait) {
  std::size_t ran = fire_due_timers();
  int timeout_ms = 0;
  if (ran == 0 && max_wait > std::chrono::nanoseconds{0}) {
    // Round up so a sub-millisecond wait does not become a busy poll; timers wake earlier via timerfd.
    timeout_ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(max_wait).count());
  } else if (max_wait < std::chrono::nanoseconds{0}) {
    timeout_ms = ran == 0 ? -1 : 0;
  }
  std::array<epoll_event, 64> events{};
  const int n = ::epoll_wait(epoll_fd_, events.data(), static_cast<int>(events.size()), timeout_ms);
  for (int i = 0; i < n; ++i) {
    const std::uint64_t tag = events[static_cast<std::size_t>(i)].data.u64;
    if (tag == kTimerTag) {
      drain(timer_fd_);
      continue;
    }
    if (tag == kWakeTag) {
      drain(wake_fd_);
      ran += run_posted();
      continue;
    }
    const int fd = static_cast<int>(static_cast<std::uint32_t>(tag & 0xFFFFFFFFU));
    const auto generation = static_cast<std::uint32_t>(tag >> 32);
    const auto it = watchers_.find(fd);
    if (it == watchers_.end() || it->second->generation != generation) continue;
    std::shared_ptr<Watcher> keep = it->second;  // alive even if the callback unwatches itself
    keep->callback(from_epoll(events[static_cast<std::size_t>(i)].events));
    ++ran;
  }
  ran += fire_due_timers();
  return ran;
}

void EventLoop::run() {
  stop_.store(false);
  while (!stop_.load()) run_once(std::chrono::nanoseconds{-1});
}

void EventLoop::run_for(std::chrono::nanoseconds duration) {
  stop_.store(false);
  const MonoTime end = clock_.now() + duration;
  while (!stop_.load()) {
    const auto left = end - clock_.now();
    if (left <= std::chrono::nanoseconds{0}) break;
    run_once(std::chrono::duration_cast<std::chrono::nanoseconds>(left));
  }
}

expected<std::unique_ptr<SignalWatcher>, LinkError> SignalWatcher::create(EventLoop& loop,
                                                                          std::initializer_list<int> signals,
                                                                          std::function<void(int)> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  for (int s : signals) sigaddset(&set, s);
  if (::pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
    return unexpected(errno_error(LinkErrc::configure_failed, "pthread_sigmask"));
  }
  const int fd = ::signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  if (fd < 0) return unexpected(errno_error(LinkErrc::open_failed, "signalfd"));
  std::unique_ptr<SignalWatcher> watcher{new SignalWatcher{loop, fd}};
  auto watched = loop.watch(fd, IoEvents::readable, [fd, cb = std::move(on_signal)](IoEvents) {
    signalfd_siginfo info{};
    while (::read(fd, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) cb(static_cast<int>(info.ssi_signo));
  });
  if (!watched) return unexpected(watched.error());
  return watcher;
}

SignalWatcher::~SignalWatcher() {
  loop_.unwatch(fd_);
  ::close(fd_);
}

}  // namespace skytrack::link
