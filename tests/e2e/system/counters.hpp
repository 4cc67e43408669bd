#pragma once
// Reads the payload's exit counters ("uplink: ... refused N (unsigned N, bad signature N, replay N, ...").
#include <regex>
#include <string>

namespace skytrack::test {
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
