// The control tunables' parameter table: names fit MAVLink, defaults match, ranges are enforced.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include <skytrack/gimbal/params.hpp>

namespace skytrack::gimbal {
namespace {

TEST(ControlParamTable, NamesUniqueShortAndDefaultsMatchTheStruct) {
  const ControlParams defaults{};
  std::set<std::string> names;
  ASSERT_GE(control_param_table().size(), 10u);
  for (const auto& s : control_param_table()) {
    EXPECT_LE(s.name.size(), 16u) << s.name;
    EXPECT_TRUE(names.insert(std::string{s.name}).second) << "duplicate " << s.name;
    EXPECT_DOUBLE_EQ(defaults.*(s.member), s.default_value) << s.name;
    EXPECT_LE(s.min, s.default_value) << s.name;
    EXPECT_GE(s.max, s.default_value) << s.name;
    EXPECT_FALSE(s.description.empty()) << s.name;
  }
  EXPECT_TRUE(defaults.validate().empty());
}

TEST(ControlParamTable, SetAndGetThroughTheTable) {
  ControlParams p;
  ASSERT_TRUE(set_param(p, "GMB_KP", 4.5));
  EXPECT_DOUBLE_EQ(p.kp_per_s, 4.5);
  EXPECT_DOUBLE_EQ(*get_param(p, "GMB_KP"), 4.5);
  ASSERT_TRUE(set_param(p, "GMB_MAN_TOUT", 1.0));
  EXPECT_DOUBLE_EQ(p.manual_timeout_s, 1.0);
}

TEST(ControlParamTable, RefusesOutOfRangeUnknownAndNonFinite) {
  ControlParams p;
  EXPECT_EQ(set_param(p, "GMB_KP", 500.0).error(), ParamError::out_of_range);
  EXPECT_EQ(set_param(p, "GMB_KP", std::nan("")).error(), ParamError::not_finite);
  EXPECT_EQ(set_param(p, "GMB_NOPE", 1.0).error(), ParamError::unknown_name);
  EXPECT_EQ(get_param(p, "GMB_NOPE").error(), ParamError::unknown_name);
  EXPECT_DOUBLE_EQ(p.kp_per_s, ControlParams{}.kp_per_s);  // unchanged by the refusals
}

TEST(ControlParamTable, ValidateNamesTheBadField) {
  ControlParams p;
  p.deadband_px = -1.0;
  const auto r = p.validate();
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r.front().field, "GMB_DEADBAND_PX");
}

}  // namespace
}  // namespace skytrack::gimbal
