#pragma once
// skytrack-link's configuration: the two endpoints, the seed, and one DirectionConfig per direction.
// YAML layout (config/link.yaml is the documented example):
//
//   a: udpin:127.0.0.1:14600        # endpoint strings, see skytrack/shared/endpoint.hpp
//   b: serial:/dev/ttyUSB0:57600
//   seed: 42                        # optional; random (and printed) when absent
//   framing: auto                   # auto: MAVLink frames where found, else per read | raw | bytes
//                                   # (bytes: a serial line, faults per byte; no duplicate/reorder)
//   frame_timeout_ms: 250           # a partial frame held this long goes out as raw bytes
//   stats_interval_s: 0             # print counters every N s (0 = only on SIGUSR1 and exit)
//   return_path: authenticated      # who a udpin side answers: authenticated | any (see relay.hpp)
//   key_file: ""                    # with authenticated: frames must verify with this signing key
//   link: { ...DirectionConfig... } # both directions
//   a_to_b: { ... }                 # per-direction overrides of `link`, field by field
//   b_to_a: { ... }
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "skytrack/linkemu/fault_model.hpp"
#include "skytrack/shared/config.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::link::emu {

// Who a udpin side answers, and whose datagrams it relays (issue 11):
//   authenticated  a sender whose datagram held a frame that verified with key_file (the ground
//                  station's key), or without a key one with a good checksum; others are dropped, counted
//   any            whoever sent last, everything relayed (byte streams that are not MAVLink; unsafe:
//                  one datagram from anyone takes the answers)
enum class ReturnPath : std::uint8_t { authenticated, any };

struct EmulatorConfig {
  std::string a;  // endpoint strings
  std::string b;
  std::optional<std::uint64_t> seed;
  Framing framing = Framing::automatic;
  double frame_timeout_ms = 250.0;
  double stats_interval_s = 0.0;
  ReturnPath return_path = ReturnPath::authenticated;
  std::string key_file;  // the signing key frames must verify with ("" = a good checksum is enough)
  DirectionConfig a_to_b;
  DirectionConfig b_to_a;

  // Names every bad field ("a", "a_to_b.loss.random_pct", ...); endpoints are parsed too.
  [[nodiscard]] FieldErrors validate() const;
};

// Fills `config` from YAML text over its current values (so defaults and earlier files stay where a
// key is absent), then validates. `name` stands for the file in messages.
[[nodiscard]] std::vector<config::ConfigError> load_emulator_config(config::Reader& reader, EmulatorConfig& config);
[[nodiscard]] std::vector<config::ConfigError> load_emulator_config_file(const std::filesystem::path& file,
                                                                         EmulatorConfig& config);

// "auto" / "raw" / "bytes"
[[nodiscard]] std::optional<Framing> parse_framing(const std::string& text);

}  // namespace skytrack::link::emu
