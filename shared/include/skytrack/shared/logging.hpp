#pragma once
// Console logging set-up (library skytrack::config, which links spdlog). main makes one logger and
// passes it down (no global registry lookups in library code).
#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <string_view>

#include "skytrack/shared/expected.hpp"

namespace skytrack::config {

// "trace", "debug", "info", "warn", "error", "critical", "off"; anything else is an error naming the
// value and the accepted ones.
[[nodiscard]] expected<spdlog::level::level_enum, std::string> parse_log_level(std::string_view text);

// A logger writing to stderr (stdout stays free for a program's data), coloured when stderr is a
// terminal, pattern "12:34:56.789 [name] warn: text".
[[nodiscard]] std::shared_ptr<spdlog::logger> make_console_logger(const std::string& name,
                                                                  spdlog::level::level_enum level);

}  // namespace skytrack::config
