// skytrack-link: the autopilot pass-through emulator (DESIGN.md), and a plain serial/pty/UDP bridge
// when every fault is off (the default without --config).
//
// stdout carries the lines other programs and tests read:
//   skytrack-link seed=N
//   skytrack-link a=SPEC (DESCRIPTION) [pty=/dev/pts/N]
//   skytrack-link b=SPEC (DESCRIPTION) [pty=/dev/pts/N]
//   skytrack-link ready
//   counters a_to_b: key=value ...        (on SIGUSR1, every stats_interval_s, and at exit)
//   counters b_to_a: key=value ...
// Logs go to stderr. Exit codes: 0 after SIGINT/SIGTERM, 1 when an endpoint fails, 2 for bad usage,
// 70 for an unexpected error (skytrack/shared/main_guard.hpp).
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "frame_gate.hpp"
#include "skytrack/linkemu/emulator_config.hpp"
#include "skytrack/linkemu/relay.hpp"
#include "skytrack/shared/clock.hpp"
#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/event_loop.hpp"
#include "skytrack/shared/logging.hpp"
#include "skytrack/shared/main_guard.hpp"
#include "skytrack/shared/version.hpp"

namespace {

using skytrack::link::emu::DirectionConfig;
using skytrack::link::emu::EmulatorConfig;
using skytrack::link::emu::ReturnPath;

void say(const std::string& line) {
  std::cout << line << '\n' << std::flush;
}

// Fault flags given on the command line; each overrides the config file in the chosen directions.
struct FaultFlags {
  double rate_bps = 0, latency_ms = 0, jitter_ms = 0, loss_pct = 0, dup_pct = 0, reorder_pct = 0, corrupt_pct = 0;
  double insert_pct = 0;
  double burst_good_to_bad_pct = 0, burst_bad_to_good_pct = 0, burst_loss_in_bad_pct = 0;
  double poll_ms = 0;
  std::uint32_t bits_per_byte = 10;
  std::size_t mtu = 0, queue_bytes = 0;
  std::vector<std::string> outages;
  // Which of them were given (a flag not given leaves the config's value).
  CLI::Option *rate = nullptr, *bpb = nullptr, *lat = nullptr, *jit = nullptr, *loss = nullptr, *bgb = nullptr,
              *bbg = nullptr, *bbl = nullptr, *dup = nullptr, *reo = nullptr, *cor = nullptr, *ins = nullptr,
              *out = nullptr, *mtu_opt = nullptr, *poll = nullptr, *queue = nullptr;
};

// Everything else on the command line: the config file, the endpoints and what overrides the config's.
struct CommandLine {
  std::string config_file;
  std::string a;
  std::string b;
  std::uint64_t seed = 0;
  std::string framing;
  std::string direction = "both";
  std::string log_level = "info";
  std::string return_path;
  std::string key_file;
  double stats_interval_s = 0;
  CLI::Option *a_opt = nullptr, *b_opt = nullptr, *seed_opt = nullptr, *framing_opt = nullptr,
              *return_opt = nullptr, *key_opt = nullptr, *stats_opt = nullptr;
  FaultFlags f;
};

// "T1:T2" in seconds since start.
bool parse_outage(const std::string& text, skytrack::link::emu::Outage& out) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    std::size_t used1 = 0;
    std::size_t used2 = 0;
    const std::string s1 = text.substr(0, colon);
    const std::string s2 = text.substr(colon + 1);
    out.start_s = std::stod(s1, &used1);
    out.end_s = std::stod(s2, &used2);
    return used1 == s1.size() && used2 == s2.size();
  } catch (const std::exception&) {
    return false;
  }
}

constexpr const char* kAbout =
    "skytrack-link: relays bytes between endpoint A and endpoint B and models the slow, lossy\n"
    "autopilot pass-through (bit rate, latency, jitter, random and burst loss, duplication,\n"
    "reordering, corruption, insertion, outages, polling), on whole frames (a packet radio) or, with\n"
    "--framing bytes, on single bytes (a serial radio). With no --config and no fault flags it is a plain\n"
    "bridge. Endpoints: udp:HOST:PORT[@LPORT] (send to), udpin:ADDR:PORT (listen, reply to the\n"
    "sender whose MAVLink frames authenticated: --return-path, --key), serial:PATH[:BAUD] (default\n"
    "57600), pty:[LINK] (create a pty; its path is printed).\n"
    "Fault flags apply to --direction (both by default) and override the config file.\n"
    "Counters are printed on SIGUSR1 and at exit (SIGINT/SIGTERM).";

void add_link_options(CLI::App& app, CommandLine& c) {
  app.add_option("--config", c.config_file, "YAML file (see config/link.yaml)")->check(CLI::ExistingFile);
  c.a_opt = app.add_option("-a,--a", c.a, "endpoint A (overrides the config's a)");
  c.b_opt = app.add_option("-b,--b", c.b, "endpoint B (overrides the config's b)");
  c.seed_opt = app.add_option("--seed", c.seed, "random seed (default: from the config, else random; always printed)");
  c.framing_opt =
      app.add_option("--framing", c.framing,
                     "what a fault acts on: auto (whole MAVLink frames where found: a packet radio), raw (whole "
                     "reads/datagrams), bytes (a serial radio: loss, bursts, corruption and insertion per byte, so "
                     "frames arrive cut and merged; --dup-pct/--reorder-pct refused)")
          ->check(CLI::IsMember({"auto", "raw", "bytes"}));
  app.add_option("--direction", c.direction, "which directions the fault flags set: both, a_to_b, b_to_a")
      ->check(CLI::IsMember({"both", "a_to_b", "b_to_a"}));
  c.return_opt = app.add_option("--return-path", c.return_path,
                                "who a udpin side answers: authenticated (default: a sender whose datagram held a "
                                "frame that verified with --key, or without a key had a good checksum; other "
                                "senders' datagrams are dropped) or any (the last sender; not MAVLink)")
                     ->check(CLI::IsMember({"authenticated", "any"}));
  c.key_opt = app.add_option("--key", c.key_file, "signing key the frames of a new sender must verify with");
  c.stats_opt = app.add_option("--stats-interval-s", c.stats_interval_s, "print counters every N s (0 = off)")
                    ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", c.log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

void add_fault_options(CLI::App& app, FaultFlags& f) {
  f.rate = app.add_option("--rate-bps", f.rate_bps, "line rate in bit/s (0 = unlimited), e.g. 57600")->check(CLI::NonNegativeNumber);
  f.bpb = app.add_option("--bits-per-byte", f.bits_per_byte, "bits counted per byte (10 = UART 8N1)")->check(CLI::Range(8, 12));
  f.lat = app.add_option("--latency-ms", f.latency_ms, "fixed delay")->check(CLI::NonNegativeNumber);
  f.jit = app.add_option("--jitter-ms", f.jitter_ms, "extra delay, uniform in [0, N] (order kept)")->check(CLI::NonNegativeNumber);
  f.loss = app.add_option("--loss-pct", f.loss_pct, "random loss per frame/unit (per byte with --framing bytes), %")->check(CLI::Range(0.0, 100.0));
  f.bgb = app.add_option("--burst-good-to-bad-pct", f.burst_good_to_bad_pct, "Gilbert-Elliott: chance per unit of entering a burst, %")->check(CLI::Range(0.0, 100.0));
  f.bbg = app.add_option("--burst-bad-to-good-pct", f.burst_bad_to_good_pct, "Gilbert-Elliott: chance per unit of leaving it, %")->check(CLI::Range(0.0, 100.0));
  f.bbl = app.add_option("--burst-loss-in-bad-pct", f.burst_loss_in_bad_pct, "loss inside a burst, %")->check(CLI::Range(0.0, 100.0));
  f.dup = app.add_option("--dup-pct", f.dup_pct, "duplication, %")->check(CLI::Range(0.0, 100.0));
  f.reo = app.add_option("--reorder-pct", f.reorder_pct, "reordering (a unit is delivered after the next), %")->check(CLI::Range(0.0, 100.0));
  f.cor = app.add_option("--corrupt-pct", f.corrupt_pct, "one byte of a unit changed (each byte with --framing bytes), %")->check(CLI::Range(0.0, 100.0));
  f.ins = app.add_option("--insert-pct", f.insert_pct, "--framing bytes: a random byte inserted after each byte, %")->check(CLI::Range(0.0, 100.0));
  f.out = app.add_option("--outage", f.outages, "T1:T2 seconds since start, link down (repeatable; replaces the config's)");
  f.mtu_opt = app.add_option("--mtu", f.mtu, "most bytes per write/datagram out (0 = one unit per write)");
  f.poll = app.add_option("--poll-ms", f.poll_ms, "deliver only every N ms, in bursts (Piccolo polling)")->check(CLI::NonNegativeNumber);
  f.queue = app.add_option("--queue-bytes", f.queue_bytes, "bytes held inside the link before dropping");
}

// The given fault flags into each direction --direction names; false (after saying why) on a bad --outage.
bool apply_fault_flags(const FaultFlags& f, const std::string& direction, EmulatorConfig& cfg) {
  std::vector<skytrack::link::emu::Outage> outages;
  for (const auto& text : f.outages) {
    skytrack::link::emu::Outage o;
    if (!parse_outage(text, o)) {
      std::cerr << "skytrack-link: --outage: '" << text << "' is not T1:T2 (seconds, e.g. 10:15.5)\n";
      return false;
    }
    outages.push_back(o);
  }
  for (DirectionConfig* d : {&cfg.a_to_b, &cfg.b_to_a}) {
    if ((direction == "a_to_b" && d != &cfg.a_to_b) || (direction == "b_to_a" && d != &cfg.b_to_a)) continue;
    if (*f.rate) d->rate_bps = f.rate_bps;
    if (*f.bpb) d->bits_per_byte = f.bits_per_byte;
    if (*f.lat) d->latency_ms = f.latency_ms;
    if (*f.jit) d->jitter_ms = f.jitter_ms;
    if (*f.loss) d->loss.random_pct = f.loss_pct;
    if (*f.bgb) d->loss.burst.good_to_bad_pct = f.burst_good_to_bad_pct;
    if (*f.bbg) d->loss.burst.bad_to_good_pct = f.burst_bad_to_good_pct;
    if (*f.bbl) d->loss.burst.loss_in_bad_pct = f.burst_loss_in_bad_pct;
    if (*f.dup) d->duplicate_pct = f.dup_pct;
    if (*f.reo) d->reorder_pct = f.reorder_pct;
    if (*f.cor) d->corrupt_pct = f.corrupt_pct;
    if (*f.ins) d->insert_pct = f.insert_pct;
    if (*f.out) d->outages = outages;
    if (*f.mtu_opt) d->mtu_bytes = f.mtu;
    if (*f.poll) d->poll_interval_ms = f.poll_ms;
    if (*f.queue) d->queue_limit_bytes = f.queue_bytes;
  }
  return true;
}

// The config file with the command line over it, validated; nullopt (after saying why) when it is bad.
std::optional<EmulatorConfig> configure(const CommandLine& c) {
  EmulatorConfig cfg;
  if (!c.config_file.empty()) {
    const auto errors = skytrack::link::emu::load_emulator_config_file(c.config_file, cfg);
    if (!errors.empty()) {
      std::cerr << "skytrack-link: bad configuration:\n" << skytrack::config::to_string(errors);
      return std::nullopt;
    }
  }
  if (*c.a_opt) cfg.a = c.a;
  if (*c.b_opt) cfg.b = c.b;
  if (*c.seed_opt) cfg.seed = c.seed;
  if (*c.framing_opt) cfg.framing = *skytrack::link::emu::parse_framing(c.framing);
  if (*c.stats_opt) cfg.stats_interval_s = c.stats_interval_s;
  if (*c.return_opt) cfg.return_path = c.return_path == "any" ? ReturnPath::any : ReturnPath::authenticated;
  if (*c.key_opt) cfg.key_file = c.key_file;
  if (!apply_fault_flags(c.f, c.direction, cfg)) return std::nullopt;
  if (const auto errors = cfg.validate(); !errors.empty()) {
    std::cerr << "skytrack-link: bad settings:\n";
    for (const auto& e : errors) std::cerr << "  " << e.field << ": " << e.message << '\n';
    return std::nullopt;
  }
  return cfg;
}

// Both endpoints opened and announced on stdout; nullopt (after saying which failed) otherwise.
std::optional<std::pair<skytrack::link::OpenEndpoint, skytrack::link::OpenEndpoint>> open_endpoints(
    const EmulatorConfig& cfg) {
  auto spec_a = skytrack::link::parse_endpoint(cfg.a);
  auto spec_b = skytrack::link::parse_endpoint(cfg.b);
  auto end_a = skytrack::link::open_endpoint(*spec_a);
  if (!end_a) {
    std::cerr << "skytrack-link: endpoint a (" << cfg.a << "): " << end_a.error().message() << '\n';
    return std::nullopt;
  }
  auto end_b = skytrack::link::open_endpoint(*spec_b);
  if (!end_b) {
    std::cerr << "skytrack-link: endpoint b (" << cfg.b << "): " << end_b.error().message() << '\n';
    return std::nullopt;
  }
  for (auto [name, ep, spec] : {std::tuple{"a", &*end_a, &cfg.a}, std::tuple{"b", &*end_b, &cfg.b}}) {
    say(std::string{"skytrack-link "} + name + "=" + *spec + " (" + ep->transport().describe() + ")" +
        (ep->pty_path().empty() ? "" : " pty=" + ep->pty_path()));
  }
  return std::pair{std::move(*end_a), std::move(*end_b)};
}

// Relays until SIGINT/SIGTERM, printing the counters on SIGUSR1, every stats_interval_s and at the end.
int relay_until_stopped(const EmulatorConfig& cfg, const std::shared_ptr<spdlog::logger>& log) {
  skytrack::SystemClock clock;
  auto gates = skytrack::link::emu::make_gates(cfg, clock);
  if (!gates) {
    std::cerr << "skytrack-link: " << gates.error() << '\n';
    return 2;
  }
  const std::uint64_t the_seed = cfg.seed ? *cfg.seed : (std::uint64_t{std::random_device{}()} << 32) ^ std::random_device{}();
  say("skytrack-link seed=" + std::to_string(the_seed));
  auto ends = open_endpoints(cfg);
  if (!ends) return 1;
  auto loop = skytrack::link::EventLoop::create(clock);
  if (!loop) {
    std::cerr << "skytrack-link: " << loop.error().message() << '\n';
    return 1;
  }
  skytrack::link::emu::Relay relay{**loop, ends->first.transport(), ends->second.transport(), cfg, the_seed, log,
                                   std::move(*gates)};
  auto signals = skytrack::link::SignalWatcher::create(**loop, {SIGINT, SIGTERM, SIGUSR1, SIGPIPE}, [&](int sig) {
    if (sig == SIGUSR1) {
      std::cout << relay.counters_text() << std::flush;
    } else if (sig != SIGPIPE) {
      (*loop)->stop();
    }
  });
  if (!signals) {
    std::cerr << "skytrack-link: " << signals.error().message() << '\n';
    return 1;
  }
  if (auto started = relay.start(); !started) {
    std::cerr << "skytrack-link: " << started.error().message() << '\n';
    return 1;
  }
  if (cfg.stats_interval_s > 0) {
    (*loop)->call_every(std::chrono::nanoseconds{static_cast<std::int64_t>(cfg.stats_interval_s * 1e9)},
                        [&] { std::cout << relay.counters_text() << std::flush; });
  }
  log->info("relaying {} <-> {}{}", cfg.a, cfg.b,
            cfg.a_to_b.transparent() && cfg.b_to_a.transparent() ? " (all faults off: plain bridge)" : "");
  say("skytrack-link ready");
  (*loop)->run();
  std::cout << relay.counters_text() << std::flush;
  return relay.failed() ? 1 : 0;
}

int run(int argc, char** argv) {
  CLI::App app{kAbout};
  app.set_version_flag("--version", std::string{skytrack::version_string()});
  CommandLine c;
  add_link_options(app, c);
  add_fault_options(app, c.f);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  auto level = skytrack::config::parse_log_level(c.log_level);
  auto log = skytrack::config::make_console_logger("link", level ? *level : spdlog::level::info);
  const auto cfg = configure(c);
  if (!cfg) return 2;
  return relay_until_stopped(*cfg, log);
}

}  // namespace

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-link", [&] { return run(argc, argv); });
}
