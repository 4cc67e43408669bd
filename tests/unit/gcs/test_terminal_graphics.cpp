// How the console decides between symbols and sixels, and the device-attributes query on a real
// pseudo-terminal whose other end answers as a terminal would.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <thread>

#include "skytrack/gcs/console/terminal_graphics.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

constexpr const char* kVt340 = "\x1b[?63;1;2;4;6;9;15;22c";  // xterm -ti vt340

struct Probe {
  std::optional<std::string> answer;
  int calls = 0;
  std::function<std::optional<std::string>()> fn() {
    return [this] {
      ++calls;
      return answer;
    };
  }
};

GraphicsChoice choose(ConsoleGraphics g, std::vector<std::string> env, Probe& p) {
  return choose_graphics(g, env, p.fn());
}

TEST(GraphicsChoice, AForcedModeWinsWithoutAskingTheTerminal) {
  Probe p{kVt340};
  EXPECT_FALSE(choose(ConsoleGraphics::symbols, {"TERM=mlterm"}, p).sixel);
  EXPECT_TRUE(choose(ConsoleGraphics::sixel, {"TERM=dumb"}, p).sixel);
  EXPECT_TRUE(choose(ConsoleGraphics::sixel, {"TERM=tmux-256color", "TMUX=/tmp/tmux-0/default,1,0"}, p).sixel);
  EXPECT_EQ(p.calls, 0);
}

TEST(GraphicsChoice, InsideTmuxOrScreenAutoKeepsSymbols) {
  Probe p{kVt340};
  for (const auto& env : std::vector<std::vector<std::string>>{
           {"TERM=tmux-256color", "TMUX=/tmp/tmux-0/default,1,0", "TERM_PROGRAM=WezTerm"},
           {"TERM=screen-256color"},
           {"TERM=xterm-256color", "STY=1234.pts-0.host"}}) {
    const auto c = choose(ConsoleGraphics::auto_detect, env, p);
    EXPECT_FALSE(c.sixel) << env[0];
    EXPECT_NE(c.reason.find("tmux/screen"), std::string::npos) << c.reason;
  }
  EXPECT_EQ(p.calls, 0);
}

TEST(GraphicsChoice, AutoTakesSixelsFromLibchafasTerminalDatabase) {
  Probe p;
  for (const auto& env : std::vector<std::vector<std::string>>{
           {"TERM=mlterm"}, {"TERM=foot"}, {"TERM=xterm-256color", "TERM_PROGRAM=WezTerm"}}) {
    const auto c = choose(ConsoleGraphics::auto_detect, env, p);
    EXPECT_TRUE(c.sixel) << env.back() << ": " << c.reason;
    EXPECT_NE(c.reason.find("libchafa"), std::string::npos) << c.reason;
  }
  EXPECT_EQ(p.calls, 0) << "the environment told; no need to ask";
}

TEST(GraphicsChoice, ATermThatNamesSixelsIsBelieved) {
  Probe p;
  EXPECT_TRUE(choose(ConsoleGraphics::auto_detect, {"TERM=yaft-sixel"}, p).sixel);
  EXPECT_EQ(p.calls, 0);
}

TEST(GraphicsChoice, OtherwiseTheTerminalsDeviceAttributesDecide) {
  Probe vt340{kVt340};
  const auto yes = choose(ConsoleGraphics::auto_detect, {"TERM=xterm-256color"}, vt340);
  EXPECT_TRUE(yes.sixel) << yes.reason;
  EXPECT_EQ(vt340.calls, 1);
  Probe plain{std::string{"\x1b[?64;1;2;6;9;15;18;21;22c"}};  // xterm's default VT420 answer: no 4
  EXPECT_FALSE(choose(ConsoleGraphics::auto_detect, {"TERM=xterm-256color"}, plain).sixel);
  Probe silent;
  const auto none = choose(ConsoleGraphics::auto_detect, {"TERM=xterm"}, silent);
  EXPECT_FALSE(none.sixel);
  EXPECT_NE(none.reason.find("no answer"), std::string::npos) << none.reason;
  EXPECT_EQ(silent.calls, 1);
}

TEST(GraphicsChoice, NoTermOrADumbOneIsNotAsked) {
  Probe p{kVt340};
  EXPECT_FALSE(choose(ConsoleGraphics::auto_detect, {}, p).sixel);
  EXPECT_FALSE(choose(ConsoleGraphics::auto_detect, {"TERM=dumb"}, p).sixel);
  EXPECT_EQ(p.calls, 0);
}

TEST(DeviceAttributes, SixelIsAttributeFourFromTheVt220ClassOn) {
  EXPECT_TRUE(da1_has_sixel(kVt340));
  EXPECT_TRUE(da1_has_sixel("\x1b[?62;4c"));
  EXPECT_TRUE(da1_has_sixel("noise\x1b[?65;1;4;22c"));
  EXPECT_FALSE(da1_has_sixel("\x1b[?1;4c")) << "a VT100's option bits: 4 is not sixel";
  EXPECT_FALSE(da1_has_sixel("\x1b[?1;2c"));  // tmux
  EXPECT_FALSE(da1_has_sixel("\x1b[?64;1;2;6;9;15;18;21;22c"));
  EXPECT_FALSE(da1_has_sixel("\x1b[?63;44c"));
  EXPECT_FALSE(da1_has_sixel("\x1b[?63;4"));  // unfinished
  EXPECT_FALSE(da1_has_sixel("\x1b[?6x;4c"));
  EXPECT_FALSE(da1_has_sixel(""));
}

// A pseudo-terminal: the query runs on the slave side, the test plays the terminal on the master side.
class Pty : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(::openpty(&master, &slave, nullptr, nullptr, nullptr), 0); }
  void TearDown() override {
    ::close(master);
    ::close(slave);
  }
  // Reads the master side until the query arrives (or 2 s), then writes `answer`.
  std::thread terminal(std::string answer) {
    return std::thread{[this, answer] {
      std::string seen;
      const auto end = std::chrono::steady_clock::now() + 2s;
      while (seen.find("\x1b[c") == std::string::npos && std::chrono::steady_clock::now() < end) {
        char b[64];
        const ssize_t n = ::read(master, b, sizeof b);
        if (n > 0) seen.append(b, static_cast<std::size_t>(n));
      }
      query_seen = seen.find("\x1b[c") != std::string::npos;
      if (!answer.empty()) (void)::write(master, answer.data(), answer.size());
    }};
  }
  int master = -1, slave = -1;
  bool query_seen = false;
};

TEST_F(Pty, TheQueryGetsTheTerminalsAnswer) {
  auto t = terminal(kVt340);
  const auto reply = query_da1(slave, slave, 2s);
  t.join();
  EXPECT_TRUE(query_seen);
  ASSERT_TRUE(reply.has_value());
  EXPECT_TRUE(da1_has_sixel(*reply)) << *reply;
}

TEST_F(Pty, ASilentTerminalGivesNothingAfterTheTimeout) {
  auto t = terminal("");
  const auto reply = query_da1(slave, slave, 300ms);
  t.join();
  EXPECT_TRUE(query_seen);
  EXPECT_FALSE(reply.has_value());
}

TEST(DeviceAttributesQuery, NotATerminalIsNotAsked) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  EXPECT_FALSE(query_da1(fds[0], fds[1], 1s).has_value());
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  char b;
  EXPECT_EQ(::read(fds[0], &b, 1), -1) << "the query was written to something that is not a terminal";
  ::close(fds[0]);
  ::close(fds[1]);
}

}  // namespace
}  // namespace skytrack::gcs
