// Every MAV_CMD of the dialect (protocol/dialect/*.xml) is either one the payload handles — and then it works the
// same as COMMAND_LONG and as COMMAND_INT — or it is answered UNSUPPORTED; the handled list names no command the
// dialect lacks, and a gimbal device (gimbal.role: device) leaves the manager's commands to its manager.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <skytrack/payload/command_int.hpp>
#include <skytrack/test/paths.hpp>

#include "command_fixture.hpp"

namespace skytrack::payload {
namespace {

using namespace command_test;

// MAV_CMD entries of the dialect's XML files: value → name.
std::map<std::uint16_t, std::string> dialect_commands() {
  std::map<std::uint16_t, std::string> out;
  const std::regex entry{R"re(<entry\s+value="(\d+)"\s+name="(MAV_CMD_[A-Z0-9_]+)")re"};
  for (const char* file : {"common_subset.xml", "skytrack.xml"}) {
    std::ifstream in{test::source_dir() / "protocol" / "dialect" / file};
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (std::sregex_iterator it{s.begin(), s.end(), entry}, end; it != end; ++it) {
      out[static_cast<std::uint16_t>(std::stoul((*it)[1]))] = (*it)[2];
    }
  }
  return out;
}

// A valid parameter set for each handled command (so that "handled" is not mistaken for "refused").
std::array<float, 7> valid_params(MavCmd c) {
  switch (c) {
    case MavCmd::REQUEST_MESSAGE:  // params 5, 6 unused: they show a mix-up
      return {id_param(msg::CameraInformation::ID), 0, 0, 0, 5, 6, 0};
    case MavCmd::SET_MESSAGE_INTERVAL: return {id_param(msg::GimbalDeviceAttitudeStatus::ID), 100000, 0, 0, 0, 0, 0};
    case MavCmd::DO_GIMBAL_MANAGER_PITCHYAW: return {-10, 20, std::nanf(""), std::nanf(""), 16, 0, 154};
    case MavCmd::DO_GIMBAL_MANAGER_CONFIGURE: return {-2, -2, -1, -1, 0, 0, 0};
    case MavCmd::CAMERA_TRACK_POINT: return {0.3F, 0.6F, 0.05F, 0, 0, 0, 0};
    case MavCmd::CAMERA_TRACK_RECTANGLE: return {0.2F, 0.3F, 0.6F, 0.7F, 100, 0, 0};
    case MavCmd::CAMERA_STOP_TRACKING: return {};
    default: break;  // not handled: no valid set
  }
  return {};
}

std::uint8_t component_for(MavCmd c) {
  return c == MavCmd::DO_GIMBAL_MANAGER_PITCHYAW || c == MavCmd::DO_GIMBAL_MANAGER_CONFIGURE ? 154 : 100;
}

CommandTable table(bool manager = true) {
  return CommandTable{Identity{1, 100, 154},
                      {.requestable = {msg::CameraInformation::ID, msg::GimbalDeviceInformation::ID},
                       .streamable = {msg::GimbalDeviceAttitudeStatus::ID},
                       .gimbal_manager = manager}};
}

protocol::msg::CommandInt as_int(std::uint16_t command, const std::array<float, 7>& p, std::uint8_t component) {
  protocol::msg::CommandInt m;
  m.target_system = 1;
  m.target_component = component;
  m.command = command;
  m.frame = 0;
  m.param1 = p[0];
  m.param2 = p[1];
  m.param3 = p[2];
  m.param4 = p[3];
  m.x = static_cast<std::int32_t>(p[4]);
  m.y = static_cast<std::int32_t>(p[5]);
  m.z = p[6];
  return m;
}

TEST(CommandCoverage, HandledCommandsAreAllInTheDialect) {
  const auto dialect = dialect_commands();
  ASSERT_GT(dialect.size(), 5U) << "the dialect XML was not read from " << test::source_dir();
  for (const auto c : CommandTable::handled()) {
    EXPECT_TRUE(dialect.contains(static_cast<std::uint16_t>(c))) << static_cast<int>(c) << " is not in the dialect";
  }
}

TEST(CommandCoverage, EveryDialectCommandIsHandledOrUnsupportedAsLongAndAsInt) {
  const auto handled = CommandTable::handled();
  for (const auto& [value, name] : dialect_commands()) {
    const auto it = std::find(handled.begin(), handled.end(), static_cast<MavCmd>(value));
    const bool ours = it != handled.end();
    const auto params = ours ? valid_params(*it) : std::array<float, 7>{};
    const auto component = ours ? component_for(*it) : std::uint8_t{100};
    auto long_table = table();
    auto int_table = table();
    const auto as_long = to_command_long(
        [&] {
          protocol::msg::CommandLong m;
          m.target_system = 1;
          m.target_component = component;
          m.command = value;
          m.param1 = params[0], m.param2 = params[1], m.param3 = params[2], m.param4 = params[3];
          m.param5 = params[4], m.param6 = params[5], m.param7 = params[6];
          return m;
        }(),
        255, 190);
    const auto from_int = to_command_long(as_int(value, params, component), 255, 190);
    for (std::size_t k = 0; k < 7; ++k) {
      const bool same = from_int.param[k] == as_long.param[k] || (std::isnan(from_int.param[k]) && std::isnan(as_long.param[k]));
      EXPECT_TRUE(same) << name << " param" << k + 1 << ": COMMAND_INT gives " << from_int.param[k];
    }
    const auto l = long_table.decide(as_long, t0);
    const auto i = int_table.decide(from_int, t0);
    ASSERT_TRUE(l.answer) << name;
    ASSERT_TRUE(i.answer) << name;
    if (ours) {
      EXPECT_EQ(l.result, MavResult::ACCEPTED) << name << ": " << l.reason;
      EXPECT_EQ(i.result, l.result) << name << " as COMMAND_INT: " << i.reason;
      EXPECT_EQ(i.action.has_value(), l.action.has_value()) << name;
    } else {
      EXPECT_EQ(l.result, MavResult::UNSUPPORTED) << name;
      EXPECT_EQ(i.result, MavResult::UNSUPPORTED) << name << " as COMMAND_INT";
    }
  }
}

TEST(CommandCoverage, AGimbalDeviceLeavesTheManagerCommandsToItsManager) {
  auto t = table(false);
  for (const auto c : {MavCmd::DO_GIMBAL_MANAGER_PITCHYAW, MavCmd::DO_GIMBAL_MANAGER_CONFIGURE}) {
    EXPECT_EQ(t.decide(cmd(c, valid_params(c), 154), t0).result, MavResult::UNSUPPORTED) << static_cast<int>(c);
  }
}

}  // namespace
}  // namespace skytrack::payload
