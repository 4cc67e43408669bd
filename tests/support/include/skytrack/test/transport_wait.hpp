#pragma once
// Waiting helpers for tests that move bytes over a link::Transport: block on a Transport's fd with a generous timeout.
#include <poll.h>

#include <chrono>
#include <cstdint>
#include <vector>

#include "skytrack/shared/transport.hpp"

namespace skytrack::test {

// Reads whatever arrives within `timeout` (one datagram, or the bytes a stream has); empty on timeout.
inline std::vector<std::uint8_t> read_some(link::Transport& t, std::chrono::milliseconds timeout) {
  pollfd p{t.fd(), POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return {};
  std::vector<std::uint8_t> buffer(65536);
  auto n = t.read(buffer);
  if (!n) return {};
  buffer.resize(*n);
  return buffer;
}

// Reads from a stream until `count` bytes came or `timeout` passed overall.
inline std::vector<std::uint8_t> read_exactly(link::Transport& t, std::size_t count, std::chrono::milliseconds timeout) {
  std::vector<std::uint8_t> got;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (got.size() < count) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    const auto part = read_some(t, left);
    got.insert(got.end(), part.begin(), part.end());
  }
  return got;
}

// Writes all of `bytes` to a non-blocking stream, waiting for room.
inline bool write_all(link::Transport& t, std::span<const std::uint8_t> bytes, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::size_t off = 0;
  while (off < bytes.size()) {
    auto n = t.write(bytes.subspan(off));
    if (!n) return false;
    off += *n;
    if (*n == 0) {
      if (std::chrono::steady_clock::now() > end) return false;
      pollfd p{t.fd(), POLLOUT, 0};
      (void)::poll(&p, 1, 10);
    }
  }
  return true;
}

}  // namespace skytrack::test
