#include <gtest/gtest.h>

#include "skytrack/gcs/joystick/shaping.hpp"

namespace skytrack::gcs {
namespace {

AxisShaping axis(double deadband, double expo, bool inverted = false) {
  return AxisShaping{0, deadband, expo, inverted};
}

TEST(AxisShaping, InsideDeadbandIsZero) {
  EXPECT_EQ(shape_axis(0.049, axis(0.05, 0.0)), 0.0);
  EXPECT_EQ(shape_axis(-0.049, axis(0.05, 0.0)), 0.0);
}

TEST(AxisShaping, DeadbandRescalesWithoutAJump) {
  // QGC: (v - db) / (1 - db): just outside the band is ~0, full scale stays full scale.
  EXPECT_NEAR(shape_axis(0.0501, axis(0.05, 0.0)), 0.0001 / 0.95, 1e-9);
  EXPECT_NEAR(shape_axis(0.525, axis(0.05, 0.0)), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(shape_axis(1.0, axis(0.05, 0.0)), 1.0);
  EXPECT_DOUBLE_EQ(shape_axis(-1.0, axis(0.05, 0.0)), -1.0);
}

TEST(AxisShaping, ExpoFollowsQgcCubic) {
  // y = e x^3 + (1 - e) x with e = 0.5 at x = 0.5: 0.0625 + 0.25
  EXPECT_NEAR(shape_axis(0.5, axis(0.0, 0.5)), 0.3125, 1e-12);
  EXPECT_NEAR(shape_axis(-0.5, axis(0.0, 0.5)), -0.3125, 1e-12);
  EXPECT_DOUBLE_EQ(shape_axis(1.0, axis(0.0, 0.5)), 1.0);
}

TEST(AxisShaping, InversionFlipsSign) {
  EXPECT_NEAR(shape_axis(0.3, axis(0.0, 0.0, true)), -0.3, 1e-12);
}

TEST(AxisShaping, RawAxisNormalisesAndClamps) {
  EXPECT_DOUBLE_EQ(normalise_raw_axis(32767), 1.0);
  EXPECT_DOUBLE_EQ(normalise_raw_axis(-32768), -1.0);
  EXPECT_DOUBLE_EQ(normalise_raw_axis(0), 0.0);
}

TEST(JoystickConfig, ValidateNamesTheBadField) {
  JoystickConfig c;
  EXPECT_TRUE(c.validate().empty());
  c.pitch.deadband = 1.2;
  auto r = c.validate();
  ASSERT_EQ(r.size(), 1U) << skytrack::to_string(r);
  EXPECT_EQ(r.front().field, "pitch.deadband") << skytrack::to_string(r);
  c = JoystickConfig{};
  c.yaw.index = c.pitch.index;
  r = c.validate();
  ASSERT_EQ(r.size(), 1U) << skytrack::to_string(r);
  EXPECT_NE(r.front().message.find("yaw axis"), std::string::npos) << skytrack::to_string(r);
  c = JoystickConfig{};
  c.stream_rate_hz = 0;
  r = c.validate();
  ASSERT_EQ(r.size(), 1U) << skytrack::to_string(r);
  EXPECT_EQ(r.front().field, "stream_rate_hz");
}

TEST(ButtonAction, NamesRoundTrip) {
  for (auto a : {ButtonAction::track, ButtonAction::stop, ButtonAction::centre, ButtonAction::select}) {
    EXPECT_EQ(button_action_from_string(to_string(a)), a);
  }
  EXPECT_FALSE(button_action_from_string("fire").has_value());
}

TEST(StickInterpreter, ButtonsFireOnPressOnly) {
  StickInterpreter in{JoystickConfig{}};
  JoystickSample s{true, "pad", {0, 0}, {false, false, false, false}};
  EXPECT_TRUE(in.interpret(s).actions.empty());
  s.buttons[2] = true;
  auto out = in.interpret(s);
  ASSERT_EQ(out.actions.size(), 1u);
  EXPECT_EQ(out.actions[0], ButtonAction::centre);
  EXPECT_TRUE(in.interpret(s).actions.empty());  // held: no repeat
  s.buttons[2] = false;
  EXPECT_TRUE(in.interpret(s).actions.empty());
}

TEST(StickInterpreter, AxesMapToPitchAndYawWithDefaultInversion) {
  StickInterpreter in{JoystickConfig{}};
  JoystickSample s{true, "pad", {32767, -32767}, {}};
  auto out = in.interpret(s);
  EXPECT_DOUBLE_EQ(out.rates.yaw, 1.0);
  EXPECT_DOUBLE_EQ(out.rates.pitch, 1.0);  // stick pushed up (negative raw) is pitch up
}

TEST(StickInterpreter, UnpluggedGivesZeroRates) {
  StickInterpreter in{JoystickConfig{}};
  JoystickSample s{true, "pad", {20000, 20000}, {}};
  EXPECT_FALSE(in.interpret(s).rates.centred());
  s.connected = false;
  EXPECT_TRUE(in.interpret(s).rates.centred());
}

}  // namespace
}  // namespace skytrack::gcs
