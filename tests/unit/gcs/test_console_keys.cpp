#include <gtest/gtest.h>

#include "skytrack/gcs/console/controller.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

KeyPress ch(char c) { return {Key::character, c}; }
KeyPress key(Key k) { return {k, 0}; }

class Keys : public ::testing::Test {
 protected:
  std::vector<ConsoleAction> press(KeyPress k) { return c.on_key(k, shown, clock.now()); }
  void type(const std::string& s) {
    for (char x : s) press(ch(x));
  }
  FakeClock clock;
  ConsoleController c{48, 0.5, 250ms};
  std::optional<ShownFrame> shown = ShownFrame{1234, 640, 480};
};

TEST_F(Keys, ArrowJogsAndTheRateExpiresAfterTheHoldTime) {
  press(key(Key::right));
  EXPECT_DOUBLE_EQ(c.jog_rates(clock.now()).yaw, 0.5);
  clock.advance(200ms);
  press(key(Key::right));  // key repeat refreshes the hold
  clock.advance(200ms);
  EXPECT_DOUBLE_EQ(c.jog_rates(clock.now()).yaw, 0.5);
  clock.advance(100ms);
  EXPECT_TRUE(c.jog_rates(clock.now()).centred());
  press(key(Key::up));
  EXPECT_DOUBLE_EQ(c.jog_rates(clock.now()).pitch, 0.5);
  press(key(Key::down));
  EXPECT_DOUBLE_EQ(c.jog_rates(clock.now()).pitch, -0.5);
}

TEST_F(Keys, CentreStopsJoggingAndCentres) {
  press(key(Key::left));
  auto a = press(ch('c'));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<action::Centre>(a[0]));
  EXPECT_TRUE(c.jog_rates(clock.now()).centred());
}

TEST_F(Keys, SelectionNamesTheFrameItWasPlacedOn) {
  press(ch('s'));
  ASSERT_EQ(c.mode(), ConsoleMode::select);
  EXPECT_EQ(*c.selection_box(), (PixelRect{296, 216, 48, 48}));
  shown = ShownFrame{1299, 640, 480};  // a newer frame arrives while the operator moves the box
  press(key(Key::right));
  press(ch('L'));
  press(ch('+'));
  auto a = press(key(Key::enter));
  ASSERT_EQ(a.size(), 1u);
  const auto& s = std::get<action::Select>(a[0]);
  EXPECT_EQ(s.frame_id, 1234u);
  EXPECT_EQ(s.box, (PixelRect{296 + 20 - 2, 214, 52, 52}));
  EXPECT_EQ(s.frame_w, 640);
  EXPECT_EQ(c.mode(), ConsoleMode::normal);
}

TEST_F(Keys, SelectionBoxStaysInsideTheFrame) {
  press(ch('s'));
  for (int i = 0; i < 100; ++i) press(ch('L'));
  for (int i = 0; i < 100; ++i) press(ch('J'));
  const auto b = *c.selection_box();
  EXPECT_EQ(b.x + b.w, 640);
  EXPECT_EQ(b.y + b.h, 480);
  for (int i = 0; i < 100; ++i) press(ch('-'));
  EXPECT_EQ(c.selection_box()->w, 4);
}

TEST_F(Keys, SelectionWithoutAFrameIsRefused) {
  shown.reset();
  auto a = press(ch('s'));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<action::Message>(a[0]));
  EXPECT_EQ(c.mode(), ConsoleMode::normal);
}

TEST_F(Keys, EscapeCancelsSelection) {
  press(ch('s'));
  EXPECT_TRUE(press(key(Key::escape)).empty());
  EXPECT_EQ(c.mode(), ConsoleMode::normal);
  EXPECT_FALSE(c.selection_box().has_value());
}

TEST_F(Keys, UploadPromptTakesAPath) {
  press(ch('u'));
  EXPECT_EQ(c.mode(), ConsoleMode::prompt_upload);
  type("car.pgmx");
  press(key(Key::backspace));
  auto a = press(key(Key::enter));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(std::get<action::Upload>(a[0]).path, "car.pgm");
}

TEST_F(Keys, ParamPromptReadsSetsAndLists) {
  press(ch('p'));
  type("TRK_THRESH=0.85");
  auto a = press(key(Key::enter));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(std::get<action::SetParam>(a[0]).name, "TRK_THRESH");
  EXPECT_FLOAT_EQ(std::get<action::SetParam>(a[0]).value, 0.85f);
  press(ch('p'));
  type("TRK_THRESH");
  a = press(key(Key::enter));
  EXPECT_EQ(std::get<action::ReadParam>(a[0]).name, "TRK_THRESH");
  press(ch('p'));
  a = press(key(Key::enter));
  EXPECT_TRUE(std::holds_alternative<action::ListParams>(a[0]));
  press(ch('p'));
  type("X=abc");
  a = press(key(Key::enter));
  EXPECT_TRUE(std::holds_alternative<action::Message>(a[0]));
}

TEST_F(Keys, PromptSwallowsCommandKeys) {
  press(ch('u'));
  EXPECT_TRUE(press(ch('q')).empty());
  EXPECT_EQ(c.prompt_text(), "q");
  press(key(Key::escape));
  auto a = press(ch('q'));
  ASSERT_EQ(a.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<action::Quit>(a[0]));
}

TEST_F(Keys, NoJogWhileSelecting) {
  press(ch('s'));
  press(key(Key::left));
  EXPECT_TRUE(c.jog_rates(clock.now()).centred());
}

}  // namespace
}  // namespace skytrack::gcs
