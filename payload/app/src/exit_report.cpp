#include "exit_report.hpp"

#include <sys/resource.h>

#include <cstdio>

namespace skytrack::payload {
namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

void report_video(const skytrack::video::VideoStream& video) {
  const auto v = video.stats();
  std::fprintf(stderr,
               "skytrack-payload: video: offered %llu, skipped for rate %llu, dropped (encoder busy) %llu, "
               "no viewer %llu, encoded %llu (%llu B); offer() on the frame loop mean %.1f us, max %.1f us\n",
               static_cast<unsigned long long>(v.offered), static_cast<unsigned long long>(v.skipped_rate),
               static_cast<unsigned long long>(v.dropped_busy), static_cast<unsigned long long>(v.no_viewer),
               static_cast<unsigned long long>(v.encoded), static_cast<unsigned long long>(v.encoded_bytes),
               v.offered > 0 ? static_cast<double>(v.offer_ns_total) / static_cast<double>(v.offered) / 1e3 : 0.0,
               static_cast<double>(v.offer_ns_max) / 1e3);
}

}  // namespace

RunCost run_until_stopped(FrameLoop& frames, skytrack::link::EventLoop& loop, const skytrack::Clock& clock) {
  const auto start = clock.now();
  const double cpu_start = cpu_seconds();
  {
    FrameLoopThread frame_thread{frames};
    loop.run();
    frame_thread.stop();
  }
  return {skytrack::seconds_between(start, clock.now()), cpu_seconds() - cpu_start};
}

void report_at_exit(const RunCost& cost, const LoopStats& stats, const skytrack::Clock& clock,
                    const GroundLink& ground_link, const skytrack::video::VideoStream* video,
                    const FrameLoop& frames, const FrameRingLimits& ring) {
  const auto total = stats.total(clock.now());
  std::fprintf(stderr, "skytrack-payload: total: %s\n", to_string(total).c_str());
  std::fprintf(stderr, "skytrack-payload: cpu %.2f s in %.2f s wall (%.0f%% of one core)\n", cost.cpu_s, cost.wall_s,
               cost.wall_s > 0 ? 100.0 * cost.cpu_s / cost.wall_s : 0.0);
  std::fprintf(stderr, "skytrack-payload: links: %s\n", ground_link.describe_counters().c_str());
  if (video != nullptr) report_video(*video);
  const auto& ring_now = frames.ring();  // the frame thread has stopped
  std::fprintf(stderr, "skytrack-payload: frame ring: %llu frames captured, high water %.1f MiB of %.1f MiB, %zu held\n",
               static_cast<unsigned long long>(frames.frames()), static_cast<double>(ring_now.high_water_bytes()) / 1048576.0,
               static_cast<double>(ring.max_bytes) / 1048576.0, ring_now.size());
}

}  // namespace skytrack::payload
