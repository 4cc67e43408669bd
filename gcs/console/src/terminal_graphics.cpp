#include "skytrack/gcs/console/terminal_graphics.hpp"

#include <chafa.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <charconv>
#include <cstring>

extern char** environ;

namespace skytrack::gcs {

namespace {

std::optional<std::string> env_value(const std::vector<std::string>& env, std::string_view name) {
  for (const auto& e : env) {
    if (e.size() > name.size() && e.compare(0, name.size(), name) == 0 && e[name.size()] == '=') {
      return e.substr(name.size() + 1);
    }
  }
  return std::nullopt;
}

// What libchafa's terminal database makes of this environment (chafa_term_db_detect, as the chafa tool).
bool chafa_says_sixel(const std::vector<std::string>& env) {
  std::vector<gchar*> envp;
  envp.reserve(env.size() + 1);
  for (const auto& e : env) envp.push_back(const_cast<gchar*>(e.c_str()));
  envp.push_back(nullptr);
  ChafaTermDb* db = chafa_term_db_get_default();
  ChafaTermInfo* info = chafa_term_db_detect(db, envp.data());
  const bool sixel = info != nullptr && chafa_term_info_have_seq(info, CHAFA_TERM_SEQ_BEGIN_SIXELS) != FALSE;
  if (info != nullptr) chafa_term_info_unref(info);
  return sixel;
}

}  // namespace

bool da1_has_sixel(std::string_view reply) {
  const auto start = reply.find("\x1b[?");
  if (start == std::string_view::npos) return false;
  reply.remove_prefix(start + 3);
  const auto end = reply.find('c');
  if (end == std::string_view::npos) return false;
  reply = reply.substr(0, end);
  // The first number is the conformance class; only from VT220 (62) on do the others name features
  // (a VT100's "1;N" is an option bit mask, where 4 is not sixel).
  bool first = true;
  int service_class = 0;
  while (!reply.empty()) {
    const auto semi = reply.find(';');
    const auto field = reply.substr(0, semi);
    int v = -1;
    const auto [p, err] = std::from_chars(field.data(), field.data() + field.size(), v);
    if (err != std::errc{} || p != field.data() + field.size()) return false;
    if (first) {
      service_class = v;
      first = false;
    } else if (v == 4 && service_class >= 62) {
      return true;
    }
    if (semi == std::string_view::npos) break;
    reply.remove_prefix(semi + 1);
  }
  return false;
}

GraphicsChoice choose_graphics(ConsoleGraphics requested, const std::vector<std::string>& env,
                               const std::function<std::optional<std::string>()>& probe_da1) {
  switch (requested) {
    case ConsoleGraphics::symbols: return {false, "symbols (console.graphics / --graphics)"};
    case ConsoleGraphics::sixel: return {true, "sixel (console.graphics / --graphics)"};
    case ConsoleGraphics::auto_detect: break;
  }
  const std::string term = env_value(env, "TERM").value_or("");
  if (env_value(env, "TMUX") || env_value(env, "STY") || term.starts_with("screen") || term.starts_with("tmux")) {
    return {false, "symbols: inside tmux/screen (TERM=" + term + "), which do not pass sixels through"};
  }
  if (chafa_says_sixel(env)) return {true, "sixel: libchafa's terminal database has sixels for this environment"};
  if (term.find("sixel") != std::string::npos) return {true, "sixel: TERM=" + term};
  if (term.empty() || term == "dumb") return {false, "symbols: TERM is " + (term.empty() ? std::string{"unset"} : term)};
  const auto reply = probe_da1 ? probe_da1() : std::nullopt;
  if (!reply) return {false, "symbols: no answer to Primary Device Attributes (TERM=" + term + ")"};
  if (da1_has_sixel(*reply)) return {true, "sixel: the terminal lists sixel graphics (4) in its device attributes"};
  return {false, "symbols: the terminal's device attributes list no sixel graphics (TERM=" + term + ")"};
}

std::optional<std::string> query_da1(int in_fd, int out_fd, std::chrono::milliseconds timeout) {
  if (::isatty(in_fd) == 0 || ::isatty(out_fd) == 0) return std::nullopt;
  termios saved{};
  if (::tcgetattr(in_fd, &saved) != 0) return std::nullopt;
  termios raw = saved;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (::tcsetattr(in_fd, TCSANOW, &raw) != 0) return std::nullopt;
  static constexpr char kDa1[] = "\x1b[c";
  std::string reply;
  const auto complete = [&reply] {
    const auto start = reply.find("\x1b[?");
    return start != std::string::npos && reply.find('c', start) != std::string::npos;
  };
  if (::write(out_fd, kDa1, sizeof kDa1 - 1) == static_cast<ssize_t>(sizeof kDa1 - 1)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!complete()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{in_fd, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char buf[64];
      const ssize_t n = ::read(in_fd, buf, sizeof buf);
      if (n <= 0) break;
      reply.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::tcflush(in_fd, TCIFLUSH);  // whatever else came (or comes late) is not a key press
  ::tcsetattr(in_fd, TCSANOW, &saved);
  if (!complete()) return std::nullopt;
  return reply;
}

std::vector<std::string> process_environment() {
  std::vector<std::string> out;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) out.emplace_back(*e);
  return out;
}

}  // namespace skytrack::gcs
