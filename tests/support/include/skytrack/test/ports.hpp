#pragma once
#include <cstdint>

namespace skytrack::test {
// A UDP port on 127.0.0.1 that was free a moment ago (bound to port 0, read back, released).
// Each call returns a different port within one test process.
[[nodiscard]] std::uint16_t free_udp_port();
}  // namespace skytrack::test
