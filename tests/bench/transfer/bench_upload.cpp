// Template upload time over skytrack-link at 57600 bit/s, as a ratio to the ideal time (the patch's
// chunks and BEGIN with signed MAVLink 2 framing at the line rate), for the paper's 22x36 patch and a
// 64x64 one at 0, 10 and 30 % frame loss each way. Several seeds per case; median and worst printed.
//   build/bin/bench_upload [--seeds N] [--latency-ms MS]   (jitter is a third of the latency)
// The ideal excludes latency, so with latency on, small patches are dominated by the final round trip.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "skytrack/test/paths.hpp"
#include "upload_harness.hpp"

int main(int argc, char** argv) {
  int seeds = 5;
  int latency_ms = 60;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0) seeds = std::stoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--latency-ms") == 0) latency_ms = std::stoi(argv[i + 1]);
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
        skytrack::test::TempDir dir{"bench-upload"};
        skytrack::test::UploadRun run;
        run.image = image;
        run.seed = static_cast<std::uint32_t>(1000 + s);
        run.work_dir = dir.path();
        run.link_flags = {"--loss-pct", std::to_string(loss), "--latency-ms", std::to_string(latency_ms),
                          "--jitter-ms", std::to_string(latency_ms / 3)};
        const auto r = skytrack::test::run_upload(run);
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
