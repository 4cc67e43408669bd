#include "skytrack/linkemu/emulator_config.hpp"

#include "skytrack/shared/endpoint.hpp"
#include "skytrack/shared/stats_interval.hpp"

namespace skytrack::link::emu {
namespace {

void read_direction(const config::Node& n, DirectionConfig& d) {
  if (!n.expect_map()) return;
  n.read("rate_bps", d.rate_bps);
  n.read("bits_per_byte", d.bits_per_byte);
  n.read("latency_ms", d.latency_ms);
  n.read("jitter_ms", d.jitter_ms);
  n.read("duplicate_pct", d.duplicate_pct);
  n.read("reorder_pct", d.reorder_pct);
  n.read("reorder_max_hold_ms", d.reorder_max_hold_ms);
  n.read("corrupt_pct", d.corrupt_pct);
  n.read("insert_pct", d.insert_pct);
  n.read("mtu_bytes", d.mtu_bytes);
  n.read("poll_interval_ms", d.poll_interval_ms);
  n.read("queue_limit_bytes", d.queue_limit_bytes);
  const config::Node loss = n.child("loss");
  if (loss.expect_map()) {
    loss.read("random_pct", d.loss.random_pct);
    const config::Node burst = loss.child("burst");
    if (burst.expect_map()) {
      burst.read("good_to_bad_pct", d.loss.burst.good_to_bad_pct);
      burst.read("bad_to_good_pct", d.loss.burst.bad_to_good_pct);
      burst.read("loss_in_bad_pct", d.loss.burst.loss_in_bad_pct);
      burst.read("loss_in_good_pct", d.loss.burst.loss_in_good_pct);
    }
  }
  const config::Node outages = n.child("outages");
  if (!outages.present()) return;
  if (!outages.is_sequence()) {
    outages.error("expected a list of {start_s, end_s}");
    return;
  }
  d.outages.clear();
  for (std::size_t i = 0; i < outages.size(); ++i) {
    const config::Node o = outages.at(i);
    Outage out;
    if (o.expect_map()) {
      (void)o.require("start_s", out.start_s);
      (void)o.require("end_s", out.end_s);
    }
    d.outages.push_back(out);
  }
}

}  // namespace

std::optional<Framing> parse_framing(const std::string& text) { return value_of(kFramingNames, text); }

FieldErrors EmulatorConfig::validate() const {
  FieldErrors errors;
  if (a.empty()) {
    errors.push_back({"a", "missing (an endpoint such as udpin:127.0.0.1:14600)"});
  } else if (auto spec = parse_endpoint(a); !spec) {
    errors.push_back({"a", spec.error().message});
  }
  if (b.empty()) {
    errors.push_back({"b", "missing (an endpoint such as udp:127.0.0.1:14601)"});
  } else if (auto spec = parse_endpoint(b); !spec) {
    errors.push_back({"b", spec.error().message});
  }
  if (!(frame_timeout_ms > 0.0)) errors.push_back({"frame_timeout_ms", "must be > 0"});
  check_stats_interval(errors, "stats_interval_s", stats_interval_s, 86400.0);
  if (return_path == ReturnPath::any && !key_file.empty()) {
    errors.push_back({"key_file", "is used only with return_path: authenticated"});
  }
  append_prefixed(errors, "a_to_b", a_to_b.validate());
  append_prefixed(errors, "b_to_a", b_to_a.validate());
  for (const auto& [name, d] : {std::pair{"a_to_b", &a_to_b}, std::pair{"b_to_a", &b_to_a}}) {
    const std::string at = name;
    if (framing == Framing::bytes) {
      if (d->duplicate_pct != 0.0) errors.push_back({at + ".duplicate_pct", "must be 0 with framing: bytes (a serial line does not duplicate)"});
      if (d->reorder_pct != 0.0) errors.push_back({at + ".reorder_pct", "must be 0 with framing: bytes (a serial line keeps order)"});
    } else if (d->insert_pct != 0.0) {
      errors.push_back({at + ".insert_pct", "needs framing: bytes (insertion acts on a byte stream)"});
    }
  }
  return errors;
}

std::vector<config::ConfigError> load_emulator_config(config::Reader& reader, EmulatorConfig& cfg) {
  config::Node root = reader.root();
  root.read("a", cfg.a);
  root.read("b", cfg.b);
  if (std::uint64_t seed = 0; root.read("seed", seed)) cfg.seed = seed;
  (void)root.read_choice("framing", cfg.framing, kFramingNames);
  root.read("frame_timeout_ms", cfg.frame_timeout_ms);
  root.read("stats_interval_s", cfg.stats_interval_s);
  (void)root.read_choice("return_path", cfg.return_path,
                         {{"authenticated", ReturnPath::authenticated}, {"any", ReturnPath::any}});
  root.read("key_file", cfg.key_file);
  read_direction(root.child("link"), cfg.a_to_b);
  read_direction(root.child("link"), cfg.b_to_a);
  read_direction(root.child("a_to_b"), cfg.a_to_b);
  read_direction(root.child("b_to_a"), cfg.b_to_a);
  reader.refuse_unread();
  {
    // Both directions come from `link` unless overridden: point at where the value was written.
    for (const auto& e : cfg.validate()) {
      std::string field = e.field;
      const auto dot = field.find('.');
      if (dot != std::string::npos && (field.starts_with("a_to_b.") || field.starts_with("b_to_a.")) &&
          !reader.has(field) && reader.has("link" + field.substr(dot))) {
        field = "link" + field.substr(dot);
      }
      bool seen = false;
      for (const auto& prior : reader.errors()) seen = seen || (prior.field == field && prior.message == e.message);
      if (!seen) reader.add_error(field, reader.line_of(field), e.message);
    }
  }
  return reader.errors();
}

std::vector<config::ConfigError> load_emulator_config_file(const std::filesystem::path& file, EmulatorConfig& cfg) {
  auto reader = config::Reader::from_file(file);
  if (!reader) return {reader.error()};
  return load_emulator_config(*reader, cfg);
}

}  // namespace skytrack::link::emu
