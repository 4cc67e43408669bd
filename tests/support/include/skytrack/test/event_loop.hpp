#pragma once
// The project's event loop for tests that drive real fds.
#include <memory>
#include <stdexcept>

#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/event_loop.hpp"

namespace skytrack::test {

// An event loop on `clock`. Throws, saying why, when it cannot be made: a test cannot go on without it.
[[nodiscard]] inline std::unique_ptr<link::EventLoop> make_event_loop(const Clock& clock) {
  auto loop = link::EventLoop::create(clock);
  if (!loop) throw std::runtime_error("cannot make an event loop: " + loop.error().message());
  return std::move(*loop);
}

}  // namespace skytrack::test
