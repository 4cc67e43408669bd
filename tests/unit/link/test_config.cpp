#include <gtest/gtest.h>

#include "skytrack/linkemu/emulator_config.hpp"
#include "skytrack/shared/config.hpp"
#include "skytrack/shared/logging.hpp"
#include "skytrack/test/paths.hpp"

using skytrack::config::ConfigError;
using skytrack::config::Reader;
using skytrack::link::emu::EmulatorConfig;
using skytrack::link::emu::load_emulator_config;

namespace {
std::vector<ConfigError> load(const std::string& yaml, EmulatorConfig& cfg) {
  auto reader = Reader::from_string(yaml, "link.yaml");
  if (!reader) return {reader.error()};
  return load_emulator_config(*reader, cfg);
}
std::string all(const std::vector<ConfigError>& errors) { return skytrack::config::to_string(errors); }
}  // namespace

TEST(LinkConfig, TheShippedExampleLoadsAndModelsTheSlowPassThrough) {
  EmulatorConfig cfg;
  const auto errors = skytrack::link::emu::load_emulator_config_file(skytrack::test::source_dir() / "config/link.yaml", cfg);
  ASSERT_TRUE(errors.empty()) << all(errors);
  EXPECT_EQ(cfg.a_to_b.rate_bps, 57600);
  EXPECT_EQ(cfg.b_to_a.rate_bps, 57600);
  EXPECT_GT(cfg.a_to_b.loss.random_pct, 0);
  EXPECT_EQ(cfg.a_to_b.outages.size(), 1U);
  EXPECT_TRUE(cfg.b_to_a.outages.empty());
}

TEST(LinkConfig, DirectionsOverrideTheSharedSectionFieldByField) {
  EmulatorConfig cfg;
  const auto errors = load(
      "a: udpin:127.0.0.1:1\nb: udp:127.0.0.1:2\nseed: 9\nframing: raw\n"
      "link:\n  rate_bps: 9600\n  loss: {random_pct: 5}\n"
      "b_to_a:\n  loss: {random_pct: 1}\n  outages: [{start_s: 1, end_s: 2.5}]\n",
      cfg);
  ASSERT_TRUE(errors.empty()) << all(errors);
  EXPECT_EQ(cfg.seed, 9U);
  EXPECT_EQ(cfg.framing, skytrack::link::emu::Framing::raw);
  EXPECT_EQ(cfg.a_to_b.loss.random_pct, 5);
  EXPECT_EQ(cfg.b_to_a.loss.random_pct, 1);
  EXPECT_EQ(cfg.b_to_a.rate_bps, 9600);
  ASSERT_EQ(cfg.b_to_a.outages.size(), 1U);
  EXPECT_EQ(cfg.b_to_a.outages[0].end_s, 2.5);
}

TEST(LinkConfig, ABadValueIsNamedWithFileLineAndFieldPath) {
  EmulatorConfig cfg;
  const auto errors = load(
      "a: udpin:127.0.0.1:1\n"
      "b: udp:127.0.0.1:2\n"
      "link:\n"
      "  rate_bps: 57600\n"
      "  latency_ms: 10\n"
      "  loss:\n"
      "    random_pct: 150\n",
      cfg);
  ASSERT_EQ(errors.size(), 1U) << all(errors);
  EXPECT_EQ(errors[0].to_string(), "link.yaml:7: link.loss.random_pct: must be in [0, 100]");
}

TEST(LinkConfig, EveryBadFieldIsReported) {
  EmulatorConfig cfg;
  const auto errors = load(
      "a: tcp:1.2.3.4:5\n"                          // 1
      "b: udp:127.0.0.1\n"                          // 2
      "frame_timeout_ms: 0\n"                       // 3
      "a_to_b:\n"                                   // 4
      "  duplicate_pct: -1\n"                       // 5
      "  outages: [{start_s: 5, end_s: 1}]\n"       // 6
      "b_to_a:\n"                                   // 7
      "  bits_per_byte: 3\n"                        // 8
      "  loss: {burst: {loss_in_bad_pct: 300}}\n",  // 9
      cfg);
  const std::string text = all(errors);
  for (const char* expected : {"link.yaml:1: a: endpoint 'tcp:1.2.3.4:5'", "link.yaml:2: b: endpoint 'udp:127.0.0.1'",
                               "link.yaml:3: frame_timeout_ms: must be > 0", "link.yaml:5: a_to_b.duplicate_pct: must be in [0, 100]",
                               "link.yaml:6: a_to_b.outages[0].end_s: must be after start_s",
                               "link.yaml:8: b_to_a.bits_per_byte: must be in [8, 12]",
                               "link.yaml:9: b_to_a.loss.burst.loss_in_bad_pct: must be in [0, 100]"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << text;
  }
  EXPECT_EQ(errors.size(), 7U) << text;
}

TEST(LinkConfig, AStatsIntervalBelowTheLimitIsRefused) {
  EmulatorConfig cfg;
  auto errors = load("a: udpin:127.0.0.1:1\nb: udp:127.0.0.1:2\nstats_interval_s: 1e-9\n", cfg);
  ASSERT_EQ(errors.size(), 1U) << all(errors);
  EXPECT_EQ(errors[0].to_string(), "link.yaml:3: stats_interval_s: must be 0 (off) or in [0.1, 86400] s");
  errors = load("a: udpin:127.0.0.1:1\nb: udp:127.0.0.1:2\nstats_interval_s: 0.1\n", cfg);
  EXPECT_TRUE(errors.empty()) << all(errors);
}

TEST(LinkConfig, AMisspeltKeyIsRefused) {
  EmulatorConfig cfg;
  const auto errors = load("a: udpin:127.0.0.1:1\nb: udp:127.0.0.1:2\nlink:\n  rate_bsp: 57600\n", cfg);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].line, 4);
  EXPECT_EQ(errors[0].field, "link.rate_bsp");
  EXPECT_NE(errors[0].message.find("unknown key"), std::string::npos);
}

TEST(LinkConfig, AWrongTypeIsNamed) {
  EmulatorConfig cfg;
  const auto errors = load("a: udpin:127.0.0.1:1\nb: udp:127.0.0.1:2\nlink:\n  rate_bps: fast\n  mtu_bytes: -4\n", cfg);
  const std::string text = all(errors);
  EXPECT_NE(text.find("link.yaml:4: link.rate_bps: expected a number, got 'fast'"), std::string::npos) << text;
  EXPECT_NE(text.find("link.yaml:5: link.mtu_bytes: value -4 out of range"), std::string::npos) << text;
}

TEST(LinkConfig, ASyntaxErrorNamesTheLine) {
  EmulatorConfig cfg;
  const auto errors = load("a: udpin:127.0.0.1:1\nlink:\n  rate_bps: [1, 2\n", cfg);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_GT(errors[0].line, 0);
  EXPECT_NE(errors[0].message.find("YAML syntax error"), std::string::npos);
}

TEST(LinkConfig, AMissingFileIsNamed) {
  EmulatorConfig cfg;
  const auto errors = skytrack::link::emu::load_emulator_config_file("/nonexistent/link.yaml", cfg);
  ASSERT_EQ(errors.size(), 1U);
  EXPECT_EQ(errors[0].to_string(), "/nonexistent/link.yaml: no such file");
}

TEST(LinkConfig, EndpointsAreRequired) {
  EmulatorConfig cfg;
  std::vector<std::string> fields;
  for (const auto& e : cfg.validate()) fields.push_back(e.field);
  EXPECT_EQ(fields, (std::vector<std::string>{"a", "b"}));
}

TEST(Logging, LevelsParseAndUnknownOnesAreNamed) {
  const auto warn = skytrack::config::parse_log_level("warn");
  ASSERT_TRUE(warn);
  EXPECT_EQ(*warn, spdlog::level::warn);
  const auto bad = skytrack::config::parse_log_level("loud");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().find("'loud'"), std::string::npos);
  const auto logger = skytrack::config::make_console_logger("test", spdlog::level::err);
  EXPECT_EQ(logger->level(), spdlog::level::err);
  EXPECT_EQ(logger->name(), "test");
}
