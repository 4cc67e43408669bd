#pragma once
// Helpers shared by the protocol unit tests.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/test/mav_messages.hpp>

namespace skytrack::protocol::testing {

using test::gimbal_heartbeat;

// The bytes of an encoded frame, to compare with a reference vector.
inline std::vector<std::uint8_t> bytes_of(const EncodedFrame& f) { return {f.span().begin(), f.span().end()}; }

// "fd 09 00" -> bytes; anything but hex digit pairs separated by spaces or '|' is a test bug.
inline std::vector<std::uint8_t> hex(const std::string& text) {
  std::vector<std::uint8_t> out;
  std::istringstream in{text};
  std::string tok;
  while (in >> tok) {
    if (tok == "|") continue;
    out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  }
  return out;
}

}  // namespace skytrack::protocol::testing
