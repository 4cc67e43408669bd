#pragma once
// A syntax check of link endpoints for config validation, so a typo is named at start-up with its
// field: udp:HOST:PORT (send to), udpin:ADDR:PORT (listen on), serial:DEV:BAUD, pty:PATH.
// Opening them is the links library's job.
#include <charconv>
#include <optional>
#include <string>
#include <string_view>

namespace skytrack::payload {

[[nodiscard]] inline std::optional<std::string> endpoint_syntax_problem(std::string_view text,
                                                                        bool may_be_serial) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos) {
    return "expected udp:HOST:PORT, udpin:ADDR:PORT or serial:DEV:BAUD (got \"" + std::string{text} +
           "\")";
  }
  const auto kind = text.substr(0, colon);
  const auto rest = text.substr(colon + 1);
  const auto last = rest.rfind(':');
  const auto number_ok = [](std::string_view s, long lo, long hi) {
    long v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc{} && p == s.data() + s.size() && v >= lo && v <= hi;
  };
  if (kind == "udp" || kind == "udpin" || kind == "udpout") {
    if (last == std::string_view::npos || last == 0 || !number_ok(rest.substr(last + 1), 1, 65535)) {
      return "expected " + std::string{kind} + ":HOST:PORT with a port 1..65535 (got \"" +
             std::string{text} + "\")";
    }
    return std::nullopt;
  }
  if (kind == "serial" || kind == "pty") {
    if (!may_be_serial) return "this link must be UDP (got \"" + std::string{text} + "\")";
    if (kind == "pty") return rest.empty() ? std::optional<std::string>{"pty: needs a path"} : std::nullopt;
    if (last == std::string_view::npos || last == 0 || !number_ok(rest.substr(last + 1), 50, 4000000)) {
      return "expected serial:DEVICE:BAUD (got \"" + std::string{text} + "\")";
    }
    return std::nullopt;
  }
  return "unknown link kind \"" + std::string{kind} + "\" (udp, udpin, serial, pty)";
}

}  // namespace skytrack::payload
