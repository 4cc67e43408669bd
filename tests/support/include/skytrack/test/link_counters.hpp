#pragma once
// Reads skytrack-link's counters from its output: "counters a_to_b: bytes_in=… corrupted=N …", printed on
// SIGUSR1, every stats interval and at exit. The last report wins.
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

}  // namespace skytrack::test
