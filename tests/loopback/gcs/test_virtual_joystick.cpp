// A real SDL2 joystick (SDL's virtual driver, read through the normal joystick API) drives the reader,
// the shaping and the streamer: what would go on the wire is checked, including release and unplug.
#include <SDL.h>
#include <gtest/gtest.h>

#include <vector>

#include "skytrack/gcs/joystick/sdl_joystick.hpp"
#include "skytrack/gcs/joystick/streamer.hpp"
#include "skytrack/test/virtual_pad.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

class VirtualJoystick : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = SdlJoystick::open("skytrack virtual");
    ASSERT_TRUE(r.has_value()) << r.error();
    reader_ = std::move(*r);
    ASSERT_TRUE(pad_.plug()) << SDL_GetError();
  }
  void TearDown() override {
    (void)pad_.unplug();
    reader_.reset();
  }
  void unplug() { ASSERT_TRUE(pad_.unplug()) << SDL_GetError(); }

  // One 10 ms tick: read the stick, shape, maybe send.
  void tick(StickInterpreter& in, SetpointStreamer& streamer) {
    auto out = in.interpret(reader_->poll());
    for (auto a : out.actions) actions_.push_back(a);
    if (auto sp = streamer.update(out.rates, clock_.now())) sent_.push_back(*sp);
    clock_.advance(10ms);
  }

  FakeClock clock_;
  std::unique_ptr<SdlJoystick> reader_;
  skytrack::test::VirtualPad pad_;
  std::vector<ManualRates> sent_;
  std::vector<ButtonAction> actions_;
};

TEST_F(VirtualJoystick, StickDeflectionStreamsShapedRatesAndReleaseSendsZero) {
  JoystickConfig cfg;
  cfg.yaw = {0, 0.1, 0.0, false};
  cfg.pitch = {1, 0.1, 0.0, true};
  StickInterpreter in{cfg};
  SetpointStreamer streamer{StreamPolicy{50ms, 300ms, 0.01}};  // at most 20 Hz, unchanged every 300 ms

  for (int i = 0; i < 10; ++i) tick(in, streamer);
  ASSERT_TRUE(reader_->poll().connected);
  EXPECT_TRUE(sent_.empty()) << "centred stick sent something";

  // Half right, a quarter forward (negative y on a stick).
  pad_.set_axes(16384, -8192);
  for (int i = 0; i < 100; ++i) tick(in, streamer);  // 1 s held: the first one and the keepalives
  ASSERT_GE(sent_.size(), 3u);
  EXPECT_LE(sent_.size(), 5u);
  const double x = 16384.0 / 32767.0, y = 8192.0 / 32767.0;
  EXPECT_NEAR(sent_.back().yaw, (x - 0.1) / 0.9, 1e-6);
  EXPECT_NEAR(sent_.back().pitch, (y - 0.1) / 0.9, 1e-6);

  // Back inside the deadband: one zero, then silence.
  pad_.set_axes(1000, -1000);
  const auto before = sent_.size();
  for (int i = 0; i < 100; ++i) tick(in, streamer);
  ASSERT_EQ(sent_.size(), before + 1);
  EXPECT_TRUE(sent_.back().centred());
}

TEST_F(VirtualJoystick, UnplugWhileDeflectedSendsZeroAndReplugIsFound) {
  StickInterpreter in{JoystickConfig{}};
  SetpointStreamer streamer{StreamPolicy{}};
  pad_.set_axes(32767, 0);
  for (int i = 0; i < 20; ++i) tick(in, streamer);
  ASSERT_FALSE(sent_.empty());
  EXPECT_DOUBLE_EQ(sent_.back().yaw, 1.0);

  unplug();
  const auto before = sent_.size();
  for (int i = 0; i < 50; ++i) tick(in, streamer);
  ASSERT_EQ(sent_.size(), before + 1) << "unplug must send exactly one zero";
  EXPECT_TRUE(sent_.back().centred());
  EXPECT_FALSE(reader_->poll().connected);
  EXPECT_EQ(reader_->take_event(), "joystick removed");

  ASSERT_TRUE(pad_.plug()) << SDL_GetError();
  EXPECT_TRUE(reader_->poll().connected);
  EXPECT_NE(reader_->take_event().find("joystick connected"), std::string::npos);
}

TEST_F(VirtualJoystick, ButtonsBecomeActions) {
  StickInterpreter in{JoystickConfig{}};
  SetpointStreamer streamer{StreamPolicy{}};
  tick(in, streamer);
  pad_.set_button(0, true);
  tick(in, streamer);
  tick(in, streamer);
  pad_.set_button(0, false);
  pad_.set_button(2, true);
  tick(in, streamer);
  ASSERT_EQ(actions_.size(), 2u);
  EXPECT_EQ(actions_[0], ButtonAction::track);
  EXPECT_EQ(actions_[1], ButtonAction::centre);
  EXPECT_TRUE(sent_.empty());
}

}  // namespace
}  // namespace skytrack::gcs
