#pragma once
// The counters the project's programs print, read back for tests: skytrack-link's ("counters a_to_b:
// bytes_in=… corrupted=N …", on SIGUSR1, every stats interval and at exit) and the payload's uplink
// refusals ("uplink: rx … refused N (unsigned N, bad signature N, replay N, too old N …"). The last
// report in the text wins.
#include <cstdint>
#include <regex>
#include <string>

namespace skytrack::test {

// The value of `key` (e.g. "delivered_frames", "corrupted") for `direction` ("a_to_b" or "b_to_a"),
// or 0 when no report names it.
inline std::uint64_t link_counter(const std::string& text, const std::string& direction, const std::string& key) {
  const std::regex re{"counters " + direction + ":[^\\n]* " + key + "=([0-9]+)"};
  std::uint64_t last = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    last = std::stoull((*it)[1].str());
  }
  return last;
}

// The payload's uplink counters; every field -1 when no report is in `log`.
struct RefusalCounts {
  long unsigned_frames = -1, bad_signature = -1, replay = -1, too_old = -1, accepted = -1;
};
inline RefusalCounts uplink_refusals(const std::string& log) {
  RefusalCounts c;
  std::smatch m;
  const std::regex re{R"(uplink: rx \d+ B, \d+ frames, (\d+) accepted, refused \d+ \(unsigned (\d+), bad signature (\d+), replay (\d+), too old (\d+))"};
  std::string::const_iterator from = log.begin();
  while (std::regex_search(from, log.end(), m, re)) {  // the last report wins (the one at exit)
    c.accepted = std::stol(m[1]);
    c.unsigned_frames = std::stol(m[2]);
    c.bad_signature = std::stol(m[3]);
    c.replay = std::stol(m[4]);
    c.too_old = std::stol(m[5]);
    from = m.suffix().first;
  }
  return c;
}
}  // namespace skytrack::test
