#include "skytrack/shared/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <array>

namespace skytrack::config {

expected<spdlog::level::level_enum, std::string> parse_log_level(std::string_view text) {
  struct Entry {
    std::string_view name;
    spdlog::level::level_enum level;
  };
  constexpr std::array levels{Entry{"trace", spdlog::level::trace}, Entry{"debug", spdlog::level::debug},
                              Entry{"info", spdlog::level::info},   Entry{"warn", spdlog::level::warn},
                              Entry{"error", spdlog::level::err},   Entry{"critical", spdlog::level::critical},
                              Entry{"off", spdlog::level::off}};
  for (const auto& e : levels) {
    if (e.name == text) return e.level;
  }
  return unexpected("log level '" + std::string{text} + "' is not one of trace, debug, info, warn, error, critical, off");
}

std::shared_ptr<spdlog::logger> make_console_logger(const std::string& name, spdlog::level::level_enum level) {
  auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>(name, std::move(sink));
  logger->set_pattern("%H:%M:%S.%e [%n] %^%l%$: %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  return logger;
}

}  // namespace skytrack::config
