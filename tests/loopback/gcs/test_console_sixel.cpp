// The console on a pseudo-terminal this test holds the other end of — 100x30 cells of 10x20 pixels, as
// a terminal reports them — against the real payload: every byte it writes is read here, and the
// test answers the device-attributes query the way a terminal would (or stays silent, like one that
// does not know it). What is checked: in sixel mode each frame goes out as one well-formed sixel image
// at the frame pane's corner (cursor saved, moved, restored), sized to the pane, and only when the
// frame changed; in symbols mode no sixel sequence at all; and how auto mode decides.
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <regex>

#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

class PtyTerminal {
 public:
  PtyTerminal(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
    winsize ws{};
    ws.ws_row = 30;
    ws.ws_col = 100;
    ws.ws_xpixel = 1000;
    ws.ws_ypixel = 600;
    pid_ = ::forkpty(&master_, nullptr, nullptr, &ws);
    if (pid_ == 0) {
      std::vector<char*> a, e;
      for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
      a.push_back(nullptr);
      for (const auto& s : env) e.push_back(const_cast<char*>(s.c_str()));
      e.push_back(nullptr);
      ::execve(a[0], a.data(), e.data());
      ::_exit(127);
    }
    EXPECT_GT(pid_, 0) << "forkpty failed";
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~PtyTerminal() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGTERM);
      for (int i = 0; i < 50 && !reap(); ++i) std::this_thread::sleep_for(100ms);
      if (!exited_) {
        ::kill(pid_, SIGKILL);
        (void)reap(true);
      }
    }
    if (master_ >= 0) ::close(master_);
  }
  PtyTerminal(const PtyTerminal&) = delete;
  PtyTerminal& operator=(const PtyTerminal&) = delete;

  // Reads what the program wrote for `d`; answers device-attributes queries with `da1_answer` (if any).
  void pump(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[65536];
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) break;
      out_.append(buf, static_cast<std::size_t>(n));
      for (std::size_t at; (at = out_.find("\x1b[c", answered_)) != std::string::npos;) {
        answered_ = at + 3;
        ++queries_;
        if (!da1_answer.empty()) (void)::write(master_, da1_answer.data(), da1_answer.size());
      }
    }
  }
  bool pump_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!done() && std::chrono::steady_clock::now() < end) pump(100ms);
    return done();
  }
  void type(const std::string& keys) { (void)::write(master_, keys.data(), keys.size()); }
  bool wait_exit(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!reap() && std::chrono::steady_clock::now() < end) pump(50ms);
    return exited_;
  }
  [[nodiscard]] const std::string& output() const { return out_; }
  [[nodiscard]] int queries() const { return queries_; }
  std::string da1_answer;

 private:
  bool reap(bool block = false) {
    int status = 0;
    if (::waitpid(pid_, &status, block ? 0 : WNOHANG) == pid_) exited_ = true;
    return exited_;
  }
  int master_ = -1;
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string out_;
  std::size_t answered_ = 0;
  int queries_ = 0;
};

struct SixelSeen {
  std::string cursor_move;  // the CUP before it
  int width = 0, height = 0;
  bool terminated = false;
};

// Every "ESC 7 ESC [ r ; c H ESC P ... q "1;1;W;H ... ESC \ ESC 8" the console wrote.
std::vector<SixelSeen> sixels_in(const std::string& out) {
  std::vector<SixelSeen> v;
  static const std::regex head{"\x1b" "7(\x1b\\[\\d+;\\d+H)\x1bP[0-9;]*q\"1;1;(\\d+);(\\d+)"};
  for (auto it = std::sregex_iterator(out.begin(), out.end(), head); it != std::sregex_iterator(); ++it) {
    SixelSeen s;
    s.cursor_move = (*it)[1];
    s.width = std::stoi((*it)[2]);
    s.height = std::stoi((*it)[3]);
    const auto st = out.find("\x1b\\", static_cast<std::size_t>(it->position()));
    s.terminated = st != std::string::npos && out.compare(st + 2, 2, "\x1b" "8") == 0;
    v.push_back(s);
  }
  return v;
}

std::vector<std::string> terminal_env(std::vector<std::string> extra = {}) {
  std::vector<std::string> env{"TERM=xterm-256color", "LANG=C.UTF-8", "HOME=/tmp",
                               "PATH=/usr/bin:/bin"};
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

// The real payload, the console's command line pointed at it, and what the console wrote to the session's
// event log.
class ConsoleSixel : public ::testing::Test {
 protected:
  [[nodiscard]] std::vector<std::string> console(const std::string& graphics) const {
    return console_argv(h, {"--graphics", graphics});
  }
  [[nodiscard]] std::string events() const { return slurp(h.dir() / "session" / "events.log"); }
  PayloadHarness h;
};

TEST_F(ConsoleSixel, EachNewFrameIsOneWellFormedSixelImageAtThePaneSizedToIt) {
  PtyTerminal t{console("sixel"), terminal_env()};
  ASSERT_TRUE(t.pump_until([&] { return sixels_in(t.output()).size() >= 3; }, 30s))
      << "no sixel images; events:\n" << events();
  t.pump(2s);  // 20 redraws at 10 Hz, about 4 new frames
  t.type("q");
  ASSERT_TRUE(t.wait_exit(20s));
  const auto images = sixels_in(t.output());
  // The payload's frames are 320x240 (4:3, the sim's 640x480 sampled at frame_max_width 320); the pane is 61x21 cells of 10x20 px (610x420 px): 56x21 cells.
  for (const auto& s : images) {
    EXPECT_EQ(s.cursor_move, "\x1b[2;1H") << "not at the frame pane's top left corner (row 2, column 1)";
    EXPECT_EQ(s.width, 560);
    EXPECT_EQ(s.height, 420);
    EXPECT_TRUE(s.terminated) << "no ESC \\ then the cursor restore after the image";
  }
  const auto received = jpegs_in(h.dir() / "session" / "frames");
  std::cout << images.size() << " sixel images written for " << received << " frames received\n";
  EXPECT_LE(images.size(), received) << "an image was written again with no new frame";
  EXPECT_NE(events().find("console graphics: sixel (console.graphics / --graphics)"),
            std::string::npos);
}

TEST_F(ConsoleSixel, SymbolsModeWritesNoSixelSequence) {
  PtyTerminal t{console("symbols"), terminal_env()};
  ASSERT_TRUE(t.pump_until([&] { return jpegs_in(h.dir() / "session" / "frames") >= 3; }, 30s));
  t.pump(1s);
  t.type("q");
  ASSERT_TRUE(t.wait_exit(20s));
  EXPECT_NE(t.output().find("frame #"), std::string::npos) << "the frame pane was not drawn";
  EXPECT_EQ(t.output().find("\x1bP"), std::string::npos) << "a DCS (sixel) sequence in symbols mode";
  EXPECT_EQ(t.queries(), 0) << "a forced mode must not query the terminal";
}

TEST_F(ConsoleSixel, AutoUsesSixelsWhenTheTerminalListsThemInItsDeviceAttributes) {
  PtyTerminal t{console("auto"), terminal_env()};
  t.da1_answer = "\x1b[?63;1;2;4;6;9;15;22c";  // what xterm -ti vt340 answers
  ASSERT_TRUE(t.pump_until([&] { return !sixels_in(t.output()).empty(); }, 30s))
      << "events:\n" << events();
  EXPECT_EQ(t.queries(), 1);
  t.type("q");
  ASSERT_TRUE(t.wait_exit(20s));
  EXPECT_NE(events().find("sixel: the terminal lists sixel graphics"),
            std::string::npos);
}

TEST_F(ConsoleSixel, AutoStaysWithSymbolsWhenTheTerminalDoesNotAnswer) {
  PtyTerminal t{console("auto"), terminal_env()};
  ASSERT_TRUE(t.pump_until([&] { return jpegs_in(h.dir() / "session" / "frames") >= 2; }, 30s));
  t.type("q");
  ASSERT_TRUE(t.wait_exit(20s));
  EXPECT_EQ(t.queries(), 1);
  EXPECT_EQ(t.output().find("\x1bP"), std::string::npos);
  EXPECT_NE(events().find("symbols: no answer to Primary Device Attributes"),
            std::string::npos);
}

TEST_F(ConsoleSixel, AutoTakesSixelsFromLibchafasTerminalDatabaseWithoutAsking) {
  PtyTerminal t{console("auto"), terminal_env({"TERM_PROGRAM=WezTerm"})};
  ASSERT_TRUE(t.pump_until([&] { return !sixels_in(t.output()).empty(); }, 30s))
      << "events:\n" << events();
  t.type("q");
  ASSERT_TRUE(t.wait_exit(20s));
  EXPECT_EQ(t.queries(), 0);
  EXPECT_NE(events().find("libchafa's terminal database"), std::string::npos);
}

}  // namespace
}  // namespace skytrack::gcs::test
