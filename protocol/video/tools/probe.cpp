// skytrack-video-probe: plays a skytrack live stream (what the payload sends with video.enabled) and reports
// what a viewer gets: decoded frames per second of the payload's capture time, frames lost in between, and
// the latency from capture (the payload's clock, in each unit's frame stamp) to the decoded picture (this
// machine's clock; the same clock when both run here, else NTP-synchronised clocks).
//
//   skytrack-video-probe --uri udp://0.0.0.0:5600 --seconds 20 [--frames 0] [--csv FILE]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <vector>

#include <CLI/CLI.hpp>

#include <skytrack/videolink/receiver.hpp>

namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plays a skytrack video stream and reports its rate and capture-to-decode latency"};
  std::string uri = "udp://0.0.0.0:5600";
  double seconds = 20;
  std::size_t max_frames = 0;
  std::string csv;
  double skip_s = 1.0;
  app.add_option("--uri", uri, "udp://ADDRESS:PORT (listen) or rtsp://HOST:PORT/PATH");
  app.add_option("--seconds", seconds, "how long to play (wall time)")->check(CLI::Range(0.5, 3600.0));
  app.add_option("--frames", max_frames, "stop after this many decoded frames (0 = no limit)");
  app.add_option("--skip", skip_s, "seconds of the start not counted (the decoder waits for a key frame)");
  app.add_option("--csv", csv, "one line per decoded frame: frame_id,capture_unix_us,decoded_unix_us");
  CLI11_PARSE(app, argc, argv);

  skytrack::SystemClock clock;
  auto rx = skytrack::videolink::VideoReceiver::open({uri}, clock);
  if (!rx) {
    std::fprintf(stderr, "skytrack-video-probe: %s\n", rx.error().c_str());
    return 2;
  }
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    if (!out) {
      std::fprintf(stderr, "skytrack-video-probe: cannot write %s\n", csv.c_str());
      return 2;
    }
    out << "frame_id,capture_unix_us,decoded_unix_us\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const auto until = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>{seconds});
  const auto counted_from = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>{skip_s});
  std::vector<double> latency_ms;
  std::vector<skytrack::videolink::FrameStamp> stamps;
  std::size_t unstamped = 0;
  cv::Size size;
  while (std::chrono::steady_clock::now() < until && (max_frames == 0 || stamps.size() < max_frames)) {
    auto f = (*rx)->next(std::chrono::milliseconds{200});
    if (!f) {
      if (auto e = (*rx)->error(); !e.empty()) std::fprintf(stderr, "skytrack-video-probe: %s\n", e.c_str());
      continue;
    }
    size = f->image.size();
    if (std::chrono::steady_clock::now() < counted_from) continue;
    if (!f->stamp) {
      ++unstamped;
      continue;
    }
    const auto decoded_us = skytrack::to_unix_us(f->decoded_wall);
    latency_ms.push_back((static_cast<double>(decoded_us) - static_cast<double>(f->stamp->capture_unix_us)) / 1e3);
    stamps.push_back(*f->stamp);
    if (out) out << f->stamp->frame_id << ',' << f->stamp->capture_unix_us << ',' << decoded_us << '\n';
  }
  if (stamps.size() < 2) {
    std::fprintf(stderr, "skytrack-video-probe: %zu stamped frames from %s (unstamped %zu): nothing to report\n",
                 stamps.size(), uri.c_str(), unstamped);
    return 1;
  }
  const double span_s =
      static_cast<double>(stamps.back().capture_unix_us - stamps.front().capture_unix_us) / 1e6;
  std::vector<double> gaps_ms;
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    gaps_ms.push_back(static_cast<double>(stamps[i].capture_unix_us - stamps[i - 1].capture_unix_us) / 1e3);
  }
  const double median_gap = percentile(gaps_ms, 0.5);
  std::size_t missing = 0;  // frames the stream should have had between two received ones
  for (const double g : gaps_ms) missing += g > 1.5 * median_gap ? static_cast<std::size_t>(g / median_gap + 0.5) - 1 : 0;
  std::printf("stream %s: %dx%d, %zu stamped frames over %.2f s of capture time = %.2f fps (median gap %.1f ms; "
              "%zu frames missing in gaps, %zu unstamped)\n",
              uri.c_str(), size.width, size.height, stamps.size(), span_s, static_cast<double>(stamps.size() - 1) / span_s,
              median_gap, missing, unstamped);
  std::printf("latency capture -> decoded: median %.1f ms, p95 %.1f ms, min %.1f ms, max %.1f ms (%zu frames)\n",
              percentile(latency_ms, 0.5), percentile(latency_ms, 0.95), percentile(latency_ms, 0.0),
              percentile(latency_ms, 1.0), latency_ms.size());
  return 0;
}
