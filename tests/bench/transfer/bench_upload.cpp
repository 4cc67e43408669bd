// Template upload time over skytrack-link at 57600 bit/s, as a ratio to the ideal time (the patch's
// chunks and BEGIN with signed MAVLink 2 framing at the line rate), for the paper's 22x36 patch and a
// 64x64 one at 0, 10 and 30 % frame loss each way. Several seeds per case; median and worst printed.
// Both sides chatter on the other priorities meanwhile (upload_harness.hpp), as the real peers do.
// First, issue 11's case: a 150-chunk upload (200x150 grey, 30 000 bytes) on a clean link, its time,
// chunks resent and frames refused as replays by the strict verifiers (each seed).
//   build/bin/bench_upload [--seeds N] [--latency-ms MS] [--chatter-ms MS]   (jitter: a third of the latency;
//   chatter: each side's period of heartbeats, setpoints and status, 0 = none)
// The ideal excludes latency, so with latency on, small patches are dominated by the final round trip.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "skytrack/test/paths.hpp"
#include "upload_harness.hpp"

namespace {
struct Settings {
  int latency_ms = 60;
  int chatter_ms = 100;
};

// One upload of `image` through skytrack-link with `loss_pct` each way.
skytrack::test::UploadOutcome upload(const skytrack::transfer::TemplateImage& image, std::uint32_t seed, int loss_pct,
                                     const Settings& s) {
  skytrack::test::TempDir dir{"bench-upload"};
  skytrack::test::UploadRun run;
  run.image = image;
  run.seed = seed;
  run.work_dir = dir.path();
  run.limit = std::chrono::seconds{120};
  run.chatter_period = std::chrono::milliseconds{s.chatter_ms};
  run.link_flags = {"--loss-pct", std::to_string(loss_pct), "--latency-ms", std::to_string(s.latency_ms),
                    "--jitter-ms", std::to_string(s.latency_ms / 3)};
  return skytrack::test::run_upload(run);
}
}  // namespace

int main(int argc, char** argv) {
  int seeds = 5;
  Settings settings;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0) seeds = std::stoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--latency-ms") == 0) settings.latency_ms = std::stoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--chatter-ms") == 0) settings.chatter_ms = std::stoi(argv[i + 1]);
  }
  const int latency_ms = settings.latency_ms;
  {
    const auto image = skytrack::test::textured_patch(200, 150, 11);
    const double ideal = skytrack::test::ideal_upload_seconds(image, 57600);
    std::printf("150 chunks (200x150), clean link, latency %d ms: ideal %.2f s\n", latency_ms, ideal);
    for (int s = 0; s < seeds; ++s) {
      const auto r = upload(image, static_cast<std::uint32_t>(2000 + s), 0, settings);
      std::printf("  seed %d: %s in %.2f s (x%.2f), %u/%u chunks sent, %u resent, %llu replay refusals\n",
                  2000 + s, std::string{to_string(r.state)}.c_str(), r.seconds, r.seconds / ideal,
                  r.progress.chunks_sent, r.progress.chunks_total, r.progress.retransmissions,
                  static_cast<unsigned long long>(r.replay_refusals));
    }
  }
  std::printf("%-6s %5s %9s %9s %9s %9s %9s\n", "patch", "loss", "ideal_s", "median_s", "median_x", "worst_x",
              "complete");
  for (const auto& [w, h] : {std::pair{22, 36}, std::pair{64, 64}}) {
    for (const int loss : {0, 10, 30}) {
      std::vector<double> ratios;
      std::vector<double> times;
      int complete = 0;
      const auto image = skytrack::test::textured_patch(static_cast<std::uint16_t>(w), static_cast<std::uint16_t>(h), 7);
      const double ideal = skytrack::test::ideal_upload_seconds(image, 57600);
      for (int s = 0; s < seeds; ++s) {
        const auto r = upload(image, static_cast<std::uint32_t>(1000 + s), loss, settings);
        if (r.state == skytrack::transfer::UploadState::Complete && r.byte_identical) ++complete;
        times.push_back(r.seconds);
        ratios.push_back(r.seconds / ideal);
      }
      std::sort(ratios.begin(), ratios.end());
      std::sort(times.begin(), times.end());
      std::printf("%2dx%-3d %4d%% %9.3f %9.3f %9.2f %9.2f %6d/%d\n", w, h, loss, ideal, times[times.size() / 2],
                  ratios[ratios.size() / 2], ratios.back(), complete, seeds);
    }
  }
  std::printf("(latency %d ms + jitter 0..%d ms each way, signed frames, seeds 1000..%d)\n", latency_ms,
              latency_ms / 3, 1000 + seeds - 1);
  return 0;
}
