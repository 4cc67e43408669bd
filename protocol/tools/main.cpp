// skytrack-mav: what mavlogdump is to pymavlink users, for the skytrack dialect.
//   skytrack-mav dump SOURCE      frames -> one JSON object per line (stdout), parser counters (stderr)
//   skytrack-mav encode [--key F] JSON lines (stdin, as dump prints them) -> frame bytes (stdout)
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/registry.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/protocol/tlog.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/main_guard.hpp>
#include <skytrack/shared/version.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "byte_source.hpp"
#include "json_codec.hpp"

namespace skytrack::protocol::tools {
namespace {

// Set by SIGINT/SIGTERM; a signal handler can only reach a variable with static storage.
std::atomic<bool> stop_requested{false};
extern "C" void on_stop_signal(int /*sig*/) { stop_requested.store(true); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns EINTR
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void print_json_line(const Json& j, bool flush) {
  const std::string line = j.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fputc('\n', stdout);
  if (flush) std::fflush(stdout);
}

void print_parser_summary(const StreamParser& p) {
  const auto& s = p.stats();
  std::fprintf(stderr,
               "skytrack-mav: %llu frames (%llu signed, %llu MAVLink 1), %llu bad crc, %llu unknown id, "
               "%llu incompat dropped, %llu lost, %llu out of order, %llu garbage bytes of %llu\n",
               static_cast<unsigned long long>(s.good), static_cast<unsigned long long>(s.signed_frames),
               static_cast<unsigned long long>(s.v1_frames), static_cast<unsigned long long>(s.bad_crc),
               static_cast<unsigned long long>(s.unknown_id), static_cast<unsigned long long>(s.incompat_dropped),
               static_cast<unsigned long long>(s.lost), static_cast<unsigned long long>(s.out_of_order),
               static_cast<unsigned long long>(s.garbage_bytes), static_cast<unsigned long long>(s.bytes));
  for (const auto& [key, st] : p.senders()) {
    std::fprintf(stderr, "  sender %u/%u: good %llu, lost %llu, bad crc %llu, unknown id %llu, out of order %llu\n",
                 key >> 8, key & 0xFFU, static_cast<unsigned long long>(st.good),
                 static_cast<unsigned long long>(st.lost), static_cast<unsigned long long>(st.bad_crc),
                 static_cast<unsigned long long>(st.unknown_id), static_cast<unsigned long long>(st.out_of_order));
  }
}

bool is_tlog(const std::string& source, const std::string& format) {
  if (format == "tlog") return true;
  if (format == "raw") return false;
  return source.size() > 5 && source.ends_with(".tlog");
}

int dump_tlog(const std::string& path, std::uint64_t count) {
  auto reader = TlogReader::open(path);
  if (!reader) {
    std::cerr << "skytrack-mav: " << path << ": " << to_string(reader.error()) << "\n";
    return 1;
  }
  std::uint64_t n = 0;
  while (!stop_requested.load() && (count == 0 || n < count)) {
    auto rec = reader->next();
    if (!rec) break;
    print_json_line(frame_to_json(rec->frame, rec->unix_us), false);
    ++n;
  }
  std::fflush(stdout);
  const auto& s = reader->stats();
  std::fprintf(stderr, "skytrack-mav: %llu tlog records, %llu of another dialect skipped, %llu damaged bytes skipped%s\n",
               static_cast<unsigned long long>(s.records), static_cast<unsigned long long>(s.unknown_id),
               static_cast<unsigned long long>(s.skipped_bytes), s.truncated_tail ? ", truncated tail" : "");
  return 0;
}

int dump(const std::string& source, const std::string& format, std::uint32_t baud, std::uint64_t count) {
  if (is_tlog(source, format)) return dump_tlog(source, count);
  auto in = ByteSource::open(source, baud);
  if (!in) {
    std::cerr << "skytrack-mav: " << in.error() << "\n";
    return 1;
  }
  if (in->live()) std::cerr << "skytrack-mav: reading " << in->describe() << "\n";
  StreamParser parser;
  std::vector<std::uint8_t> buf(65536);
  std::uint64_t n = 0;
  bool done = false;
  while (!done) {
    const long got = in->read(buf, stop_requested);
    if (got < 0) break;
    parser.push(std::span{buf}.first(static_cast<std::size_t>(got)));
    while (auto f = parser.next()) {
      print_json_line(frame_to_json(*f), in->live());
      if (count != 0 && ++n >= count) {
        done = true;
        break;
      }
    }
  }
  if (!done) {
    parser.finish();
    while (auto f = parser.next()) print_json_line(frame_to_json(*f), false);
  }
  std::fflush(stdout);
  print_parser_summary(parser);
  if (!in->error().empty()) {
    std::cerr << "skytrack-mav: " << in->error() << "\n";
    return 1;
  }
  return 0;
}

// A clock that stands still at one wall time: `--timestamp` makes signing reproducible (the signer then
// counts up by one per frame).
class FixedClock final : public Clock {
 public:
  explicit FixedClock(WallTime t) : t_{t} {}
  [[nodiscard]] MonoTime now() const override { return MonoTime{}; }
  [[nodiscard]] WallTime wall_now() const override { return t_; }

 private:
  WallTime t_;
};

struct EncodeOptions {
  std::string key_file;
  int link_id = 0;
  std::optional<std::uint64_t> timestamp;
  bool tlog = false;
};

int encode_lines(const EncodeOptions& opt) {
  SystemClock system_clock;
  std::optional<FixedClock> fixed;
  if (opt.timestamp) {
    const auto us = std::chrono::microseconds{static_cast<std::int64_t>(*opt.timestamp * 10)};
    fixed.emplace(WallTime{std::chrono::seconds{signing_epoch_unix_s}} + std::chrono::duration_cast<WallTime::duration>(us));
  }
  const Clock& clock = fixed ? static_cast<const Clock&>(*fixed) : system_clock;
  std::optional<Signer> signer;
  if (!opt.key_file.empty()) {
    const auto key = SigningKey::load(opt.key_file);
    if (!key) {
      std::cerr << "skytrack-mav: " << opt.key_file << ": " << to_string(key.error()) << "\n";
      return 1;
    }
    if (opt.link_id < 0 || opt.link_id > 255) {
      std::cerr << "skytrack-mav: --link-id must be 0..255\n";
      return 1;
    }
    auto s = Signer::create(*key, static_cast<std::uint8_t>(opt.link_id), clock);
    if (!s) {
      std::cerr << "skytrack-mav: " << to_string(s.error()) << "\n";
      return 1;
    }
    signer.emplace(std::move(*s));
  }
  std::map<std::uint16_t, std::uint8_t> next_seq;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(std::cin, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded()) {
      std::cerr << "skytrack-mav: line " << line_no << ": not valid JSON\n";
      return 1;
    }
    auto req = json_to_request(j);
    if (!req) {
      std::cerr << "skytrack-mav: line " << line_no << ": " << req.error() << "\n";
      return 1;
    }
    FrameHeader h;
    h.sysid = req->sysid.value_or(255);
    h.compid = req->compid.value_or(static_cast<std::uint8_t>(MavComponent::MISSIONPLANNER));
    auto& seq = next_seq[static_cast<std::uint16_t>((h.sysid << 8) | h.compid)];
    h.seq = req->seq.value_or(seq);
    seq = static_cast<std::uint8_t>(h.seq + 1);
    const auto payload = std::span{req->payload}.first(req->info->max_len);
    EncodedFrame frame;
    if (req->version == 1) {
      auto v1 = encode_frame_v1(h, req->info->id, payload);
      if (!v1) {
        std::cerr << "skytrack-mav: line " << line_no << ": " << to_string(v1.error()) << "\n";
        return 1;
      }
      frame = *v1;
    } else {
      frame = encode_frame(h, req->info->id, req->info->crc_extra, payload, signer ? &*signer : nullptr);
    }
    if (opt.tlog) {
      const std::uint64_t t = req->time_usec.value_or(to_unix_us(system_clock.wall_now()));
      std::array<std::uint8_t, 8> stamp{};
      for (int i = 0; i < 8; ++i) stamp[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(t >> (56 - 8 * i));
      std::fwrite(stamp.data(), 1, stamp.size(), stdout);
      const auto f = decode_frame(frame.span());
      frame = strip_signature(*f);  // tlogs never hold signatures
    }
    std::fwrite(frame.bytes.data(), 1, frame.size, stdout);
  }
  std::fflush(stdout);
  return std::ferror(stdout) != 0 ? 1 : 0;
}

int run(int argc, char** argv) {
  CLI::App app{"skytrack-mav: dump and encode MAVLink traffic of the skytrack dialect"};
  app.set_version_flag("--version", std::string{version_string()});
  app.require_subcommand(1);

  std::string source;
  std::string format = "auto";
  std::uint32_t baud = 57600;
  std::uint64_t count = 0;
  auto* dump_cmd = app.add_subcommand("dump", "print every frame of SOURCE as one JSON object per line");
  dump_cmd->add_option("SOURCE", source, "a .tlog or raw byte-stream file, - for stdin, a link (udpin:ADDR:PORT, serial:PATH[:BAUD], pty:[LINK]) "
                       "or a serial device")
      ->required();
  dump_cmd->add_option("--format", format, "auto (by extension), tlog or raw")
      ->check(CLI::IsMember({"auto", "tlog", "raw"}));
  dump_cmd->add_option("--baud", baud, "baud rate of a serial device named by its path")->capture_default_str();
  dump_cmd->add_option("--count", count, "stop after this many messages (0 = no limit)");

  EncodeOptions enc;
  std::uint64_t timestamp = 0;
  auto* encode_cmd = app.add_subcommand("encode", "JSON lines on stdin (as dump prints them) -> frame bytes on stdout");
  encode_cmd->add_option("--key", enc.key_file, "sign with this key file (64 hex digits, mode 0600)");
  encode_cmd->add_option("--link-id", enc.link_id, "signing link id")->capture_default_str();
  auto* ts_opt = encode_cmd->add_option("--timestamp", timestamp,
                                        "first signing timestamp (10 us units since 2015-01-01; default: now)");
  encode_cmd->add_flag("--tlog", enc.tlog, "write tlog records (header.time_usec, else now) instead of bare frames");

  CLI11_PARSE(app, argc, argv);
  install_stop_handlers();
  if (dump_cmd->parsed()) return dump(source, format, baud, count);
  if (ts_opt->count() > 0) enc.timestamp = timestamp;
  return encode_lines(enc);
}

}  // namespace
}  // namespace skytrack::protocol::tools

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-mav", [&] { return skytrack::protocol::tools::run(argc, argv); });
}
