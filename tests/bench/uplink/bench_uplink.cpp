// The budget-aware uplink at the pass-through's rates (issue 12): for each rate and loss, the real payload
// (sim world), skytrack-link as the pass-through (60 ms + 0..20 ms each way, its bit rate both ways) and the
// operator's ground station (the real gcs library, tests/e2e/system/operator_station.hpp) with its budget
// told the rate. Measured, in this order, in one run of the system per case:
//   - template upload time of a 22x36 and a 64x64 grey patch (noise texture; stored, not tracked), with the
//     ideal time (its BEGIN and chunks, signed, at the line rate: the budget's chunk size) as the reference;
//   - selection to lock: the operator boxes the sim's car on the newest sampled frame; time from select()
//     to the first TRACKING status (the downlink is a direct link: what is measured is the uplink);
//   - stick to gimbal: tracking stopped, the stick goes to half yaw from rest, N times; time from the
//     rates reaching the ground station to the payload's gimbal reporting half that rate (the payload's
//     GIMBAL_DEVICE_ATTITUDE_STATUS at 50 Hz, on the ground's clock), median and 95th percentile.
// Loss: "--loss-pct L" of skytrack-link's frame mode (whole MAVLink frames lost, each way): what "10 %
// loss" means for a packet link; the byte mode's faults are exercised by the e2e tests.
//   build/bin/bench_uplink [--rates 2400,4800,9600,57600] [--loss 0,10] [--moves 12] [--seed N]
// A benchmark, not a test: it prints a table (markdown) and asserts nothing.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "operator_station.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;

namespace {

struct Case {
  double bps = 2400;
  int loss_pct = 0;
  std::uint32_t seed = 1;
  int moves = 12;
};

struct Row {
  double upload_small_s = NAN, upload_large_s = NAN, ideal_small_s = NAN, ideal_large_s = NAN;
  double select_to_lock_s = NAN;
  double stick_median_ms = NAN, stick_p95_ms = NAN;
  int stick_samples = 0;
  std::string note;
};

std::vector<int> int_list(const char* text) {
  std::vector<int> out;
  std::stringstream s{text};
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::stoi(item));
  return out;
}

transfer::TemplateImage noise_patch(std::uint16_t w, std::uint16_t h, std::uint32_t seed) {
  transfer::TemplateImage t{w, h, protocol::SkytrackPixelFormat::GREY8, std::vector<std::uint8_t>(std::size_t{w} * h)};
  std::mt19937 rng{seed};
  for (auto& b : t.bytes) b = static_cast<std::uint8_t>(rng() & 0xFF);
  return t;
}

// BEGIN (45 bytes of payload) and every chunk, signed MAVLink 2 framing, at the line rate.
double ideal_upload_s(const transfer::TemplateImage& t, const gcs::UplinkBudget& b) {
  constexpr std::size_t framing = 10 + 2 + 13;
  const std::size_t chunk = b.chunk_size();
  const std::size_t chunks = (t.bytes.size() + chunk - 1) / chunk;
  const std::size_t bytes = framing + 45 + chunks * (framing + 7) + t.bytes.size();
  return static_cast<double>(bytes * b.bits_per_byte()) / b.bits_per_second();
}

double upload_s(OperatorStation& op, const transfer::TemplateImage& t) {
  auto& gs = op.gs();
  const auto start = op.now();
  if (!gs.upload_template(t, 0)) return NAN;
  if (!op.run_until([&] { return gs.view().upload.state == "complete"; }, 180s)) return NAN;
  return seconds_between(start, op.now());
}

double select_to_lock_s(System& sys, OperatorStation& op) {
  auto& gs = op.gs();
  const auto since = op.now();
  // A frame on which the car is wholly in view (the default world's car drives out of it at times).
  const auto car_in_view = [&](std::uint32_t id) {
    const auto truth = sys.truth();
    const auto it = truth.find(id);
    const auto& v = gs.view().tracker;
    return it != truth.end() && it->second.visible && !it->second.occluded && it->second.box_x >= 0 &&
           it->second.box_y >= 0 && it->second.box_x + it->second.box_w <= v.frame_w &&
           it->second.box_y + it->second.box_h <= v.frame_h;
  };
  if (!op.run_until([&] { return gs.latest_frame() && gs.latest_frame()->received >= since &&
                                 gs.view().tracker.frame_w > 0 && car_in_view(gs.latest_frame()->header.frame_id); },
                    60s)) {
    return NAN;
  }
  const gcs::ReceivedFrame frame = *gs.latest_frame();
  const Truth t = sys.truth().at(frame.header.frame_id);
  const double k = static_cast<double>(frame.header.width) / gs.view().tracker.frame_w;
  const gcs::PixelRect box{static_cast<int>(std::lround(t.box_x * k)), static_cast<int>(std::lround(t.box_y * k)),
                           static_cast<int>(std::lround(t.box_w * k)), static_cast<int>(std::lround(t.box_h * k))};
  const auto start = op.now();
  (void)gs.select(frame.header.frame_id, box, frame.header.width, frame.header.height);
  if (!op.run_until([&] { return gs.view().tracker.state == "TRACKING"; }, 60s)) return NAN;
  return seconds_between(start, op.now());
}

// Stick steps from rest: the latency of each, in ms.
std::vector<double> stick_latencies_ms(OperatorStation& op, int moves) {
  auto& gs = op.gs();
  const PayloadTime pt{attitudes(op.wire())};
  constexpr double kRate = 0.5 * 0.5;  // half deflection of GMB_MAN_RATE 0.5 rad/s
  std::vector<double> out;
  for (int i = 0; i < moves; ++i) {
    const auto mark = op.wire().size();
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    const auto deflect = op.now();
    gs.set_manual_rates({0.0, 0.5 * sign});
    std::optional<MonoTime> moving;
    (void)op.run_until([&] {
      for (const auto& a : attitudes(op.wire(), mark)) {
        if (pt.at(a.boot_ms) >= deflect && a.pan_rate * sign >= 0.5 * kRate) moving = pt.at(a.boot_ms);
      }
      return moving.has_value();
    }, 10s);
    if (moving) out.push_back(ms_between(deflect, *moving));
    op.run_for(300ms);
    gs.set_manual_rates({});
    op.run_for(1500ms);  // stopped (the zero, or the watchdog) and the line quiet again
  }
  return out;
}

Row run_case(const Case& c) {
  SystemOptions o;
  o.seed = c.seed;
  o.uplink_framing = "auto";  // frame loss, as a packet link loses
  o.uplink_flags = {"--rate-bps", std::to_string(static_cast<int>(c.bps)), "--latency-ms", "60", "--jitter-ms", "20",
                    "--loss-pct", std::to_string(c.loss_pct)};
  o.payload_uplink_bps = c.bps;
  o.gimbal_yaml = "{ backend: sim, control: { GMB_MAN_RATE: 0.5 } }";
  gcs::GcsConfig probe;
  probe.links.uplink_bits_per_second = c.bps;
  const gcs::UplinkBudget budget{probe.links, probe.uplink_budget, true};
  const auto interval_ms = std::chrono::duration<double, std::milli>(budget.setpoint_interval(20.0)).count();
  const int keepalive_ms = std::max(300, static_cast<int>(std::ceil(interval_ms * 1.25)));
  o.extra_yaml = "watchdogs: { setpoint_timeout_ms: " + std::to_string(std::max(500, keepalive_ms * 5 / 3)) +
                 " }\ntelemetry: { attitude_hz: 50, frames_hz: 1 }\n";
  System sys{o};
  auto cfg = operator_config(sys);
  cfg.links.uplink_bits_per_second = c.bps;
  cfg.joystick.keepalive_ms = keepalive_ms;
  OperatorStation op{cfg};
  Row row;
  if (!op.run_until([&] { return op.gs().view().camera_information && attitudes(op.wire()).size() > 20; }, 60s)) {
    row.note = "payload not discovered";
    return row;
  }
  const auto small = noise_patch(22, 36, c.seed), large = noise_patch(64, 64, c.seed + 1);
  row.ideal_small_s = ideal_upload_s(small, budget);
  row.ideal_large_s = ideal_upload_s(large, budget);
  row.upload_small_s = upload_s(op, small);
  row.upload_large_s = upload_s(op, large);
  row.select_to_lock_s = select_to_lock_s(sys, op);
  const auto stop = op.gs().stop_tracking(20.0);
  (void)op.run_until([&] { return op.gs().command_outcome(stop).has_value(); }, 25s);
  op.run_for(1s);
  const auto lat = stick_latencies_ms(op, c.moves);
  row.stick_samples = static_cast<int>(lat.size());
  row.stick_median_ms = percentile(lat, 0.5);
  row.stick_p95_ms = percentile(lat, 0.95);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> rates{2400, 4800, 9600, 57600}, losses{0, 10};
  Case base;
  base.seed = 1200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--rates") == 0) rates = int_list(argv[i + 1]);
    else if (std::strcmp(argv[i], "--loss") == 0) losses = int_list(argv[i + 1]);
    else if (std::strcmp(argv[i], "--moves") == 0) base.moves = std::stoi(argv[i + 1]);
    else if (std::strcmp(argv[i], "--seed") == 0) base.seed = static_cast<std::uint32_t>(std::stoul(argv[i + 1]));
    else {
      std::fprintf(stderr, "bench_uplink: unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::vector<std::string> lines;
  for (const int rate : rates) {
    for (const int loss : losses) {
      Case c = base;
      c.bps = rate;
      c.loss_pct = loss;
      c.seed = base.seed + static_cast<std::uint32_t>(rate / 100 + loss);
      std::fprintf(stderr, "bench_uplink: %d bit/s, %d %% loss, seed %u\n", rate, loss, c.seed);
      const Row r = run_case(c);
      char line[512];
      std::snprintf(line, sizeof line,
                    "| %5d | %2d %% | %6.1f s (x%.2f) | %6.1f s (x%.2f) | %5.1f s | %5.0f ms | %5.0f ms | %d |%s",
                    rate, loss, r.upload_small_s, r.upload_small_s / r.ideal_small_s, r.upload_large_s,
                    r.upload_large_s / r.ideal_large_s, r.select_to_lock_s, r.stick_median_ms, r.stick_p95_ms,
                    r.stick_samples, r.note.empty() ? "" : (" " + r.note).c_str());
      lines.emplace_back(line);
      std::printf("%s\n", line);
      std::fflush(stdout);
    }
  }
  std::printf("\n| bit/s | loss | upload 22x36 (x ideal) | upload 64x64 (x ideal) | selection to lock | stick to gimbal "
              "median | p95 | stick samples |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  return 0;
}
