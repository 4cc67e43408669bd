// How skytrack-payload's run ends: both threads run until the event loop stops, then one report on stderr
// of what the run did (loop totals, CPU, link counters, video, frame ring). The loopback and e2e tests and
// the closed-loop evaluation read these lines.
#pragma once

#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/payload/ground_link.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/video/stream.hpp>

namespace skytrack::payload {

struct RunCost {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // user + system, all threads
};

// The frame thread and the event loop until a stop signal or --duration; the frame thread is joined.
[[nodiscard]] RunCost run_until_stopped(FrameLoop& frames, link::EventLoop& loop, const Clock& clock);

// `video` null: no video line. Call after run_until_stopped (it reads the frame ring).
void report_at_exit(const RunCost& cost, const LoopStats& stats, const Clock& clock, const GroundLink& ground_link,
                    const video::VideoStream* video, const FrameLoop& frames, const FrameRingLimits& ring);

}  // namespace skytrack::payload
