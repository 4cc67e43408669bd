// A real SDL2 joystick (SDL's virtual driver, read through the normal joystick API) drives the reader,
// the shaping and the streamer: what would go on the wire is checked, including release and unplug.
#include <SDL.h>
#include <gtest/gtest.h>

#include <vector>

#include "skytrack/gcs/joystick/sdl_joystick.hpp"
#include "skytrack/gcs/joystick/streamer.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

class VirtualJoystick : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = SdlJoystick::open("skytrack virtual");
    ASSERT_TRUE(r.has_value()) << r.error();
    reader_ = std::move(*r);
    SDL_VirtualJoystickDesc desc{};
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    desc.naxes = 2;
    desc.nbuttons = 4;
    desc.name = "skytrack virtual pad";
    device_index_ = SDL_JoystickAttachVirtualEx(&desc);
    ASSERT_GE(device_index_, 0) << SDL_GetError();
    handle_ = SDL_JoystickOpen(device_index_);
    ASSERT_NE(handle_, nullptr) << SDL_GetError();
  }
  void TearDown() override {
    if (handle_ != nullptr) SDL_JoystickClose(handle_);
    if (attached()) SDL_JoystickDetachVirtual(device_index_);
    reader_.reset();
  }
  bool attached() const {
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
      if (SDL_JoystickIsVirtual(i) == SDL_TRUE) return true;
    }
    return false;
  }
  void unplug() {
    SDL_JoystickClose(handle_);
    handle_ = nullptr;
    ASSERT_EQ(SDL_JoystickDetachVirtual(device_index_), 0) << SDL_GetError();
  }

  // One 10 ms tick: read the stick, shape, maybe send.
  void tick(StickInterpreter& in, SetpointStreamer& streamer) {
    auto out = in.interpret(reader_->poll());
    for (auto a : out.actions) actions_.push_back(a);
    if (auto sp = streamer.update(out.rates, clock_.now())) sent_.push_back(*sp);
    clock_.advance(10ms);
  }

  FakeClock clock_;
  std::unique_ptr<SdlJoystick> reader_;
  int device_index_ = -1;
  SDL_Joystick* handle_ = nullptr;
  std::vector<ManualRates> sent_;
  std::vector<ButtonAction> actions_;
};

TEST_F(VirtualJoystick, StickDeflectionStreamsShapedRatesAndReleaseSendsZero) {
  JoystickConfig cfg;
  cfg.yaw = {0, 0.1, 0.0, false};
  cfg.pitch = {1, 0.1, 0.0, true};
  StickInterpreter in{cfg};
  SetpointStreamer streamer{cfg.stream_rate_hz};  // 20 Hz

  for (int i = 0; i < 10; ++i) tick(in, streamer);
  ASSERT_TRUE(reader_->poll().connected);
  EXPECT_TRUE(sent_.empty()) << "centred stick sent something";

  // Half right, a quarter forward (negative y on a stick).
  SDL_JoystickSetVirtualAxis(handle_, 0, 16384);
  SDL_JoystickSetVirtualAxis(handle_, 1, -8192);
  for (int i = 0; i < 100; ++i) tick(in, streamer);  // 1 s
  ASSERT_GE(sent_.size(), 19u);
  EXPECT_LE(sent_.size(), 21u);
  const double x = 16384.0 / 32767.0, y = 8192.0 / 32767.0;
  EXPECT_NEAR(sent_.back().yaw, (x - 0.1) / 0.9, 1e-6);
  EXPECT_NEAR(sent_.back().pitch, (y - 0.1) / 0.9, 1e-6);

  // Back inside the deadband: one zero, then silence.
  SDL_JoystickSetVirtualAxis(handle_, 0, 1000);
  SDL_JoystickSetVirtualAxis(handle_, 1, -1000);
  const auto before = sent_.size();
  for (int i = 0; i < 100; ++i) tick(in, streamer);
  ASSERT_EQ(sent_.size(), before + 1);
  EXPECT_TRUE(sent_.back().centred());
}

TEST_F(VirtualJoystick, UnplugWhileDeflectedSendsZeroAndReplugIsFound) {
  StickInterpreter in{JoystickConfig{}};
  SetpointStreamer streamer{20.0};
  SDL_JoystickSetVirtualAxis(handle_, 0, 32767);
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

  SDL_VirtualJoystickDesc desc{};
  desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  desc.naxes = 2;
  desc.nbuttons = 4;
  desc.name = "skytrack virtual pad";
  device_index_ = SDL_JoystickAttachVirtualEx(&desc);
  ASSERT_GE(device_index_, 0);
  handle_ = SDL_JoystickOpen(device_index_);
  EXPECT_TRUE(reader_->poll().connected);
  EXPECT_NE(reader_->take_event().find("joystick connected"), std::string::npos);
}

TEST_F(VirtualJoystick, ButtonsBecomeActions) {
  StickInterpreter in{JoystickConfig{}};
  SetpointStreamer streamer{20.0};
  tick(in, streamer);
  SDL_JoystickSetVirtualButton(handle_, 0, SDL_PRESSED);
  tick(in, streamer);
  tick(in, streamer);
  SDL_JoystickSetVirtualButton(handle_, 0, SDL_RELEASED);
  SDL_JoystickSetVirtualButton(handle_, 2, SDL_PRESSED);
  tick(in, streamer);
  ASSERT_EQ(actions_.size(), 2u);
  EXPECT_EQ(actions_[0], ButtonAction::track);
  EXPECT_EQ(actions_[1], ButtonAction::centre);
  EXPECT_TRUE(sent_.empty());
}

}  // namespace
}  // namespace skytrack::gcs
