#include <skytrack/gimbal/faulhaber_protocol.hpp>

#include <array>
#include <cctype>
#include <charconv>
#include <limits>

namespace skytrack::gimbal::faulhaber {

std::string_view mnemonic(Command c) {
  switch (c) {
    case Command::answer_mode: return "ANSW";
    case Command::enable: return "EN";
    case Command::disable: return "DI";
    case Command::load_absolute: return "LA";
    case Command::load_relative: return "LR";
    case Command::move: return "M";
    case Command::position: return "POS";
    case Command::status: return "GST";
    case Command::fault_status: return "GFS";
    case Command::max_speed: return "SP";
    case Command::velocity: return "V";
  }
  return "";
}

bool takes_argument(Command c) {
  switch (c) {
    case Command::answer_mode:
    case Command::load_absolute:
    case Command::load_relative:
    case Command::max_speed:
    case Command::velocity: return true;
    default: return false;
  }
}

bool is_query(Command c) {
  return c == Command::position || c == Command::status || c == Command::fault_status;
}

void encode(int node, Command c, std::optional<std::int32_t> argument, std::vector<std::uint8_t>& out) {
  std::array<char, 16> num{};
  auto put_number = [&](long long v) {
    const auto [end, ec] = std::to_chars(num.data(), num.data() + num.size(), v);
    (void)ec;  // 16 characters hold any 32-bit value
    out.insert(out.end(), num.data(), end);
  };
  if (node >= 0) put_number(node);
  for (const char ch : mnemonic(c)) out.push_back(static_cast<std::uint8_t>(ch));
  if (argument) put_number(*argument);
  out.push_back('\r');
}

std::string encode(int node, Command c, std::optional<std::int32_t> argument) {
  std::vector<std::uint8_t> bytes;
  encode(node, c, argument, bytes);
  return std::string(bytes.begin(), bytes.end());
}

void ReplyParser::reset() {
  line_.clear();
  bad_ = false;
  too_long_ = false;
}

void ReplyParser::feed(std::span<const std::uint8_t> bytes, std::vector<Item>& out) {
  for (const std::uint8_t b : bytes) {
    if (b == '\r' || b == '\n') {
      if (bad_) {
        out.emplace_back(unexpected(ParseError::bad_byte));
      } else if (too_long_) {
        out.emplace_back(unexpected(ParseError::line_too_long));
      } else if (!line_.empty()) {
        out.emplace_back(Reply{classify(line_), line_});
      }
      reset();
      continue;
    }
    // 0x11/0x13 are XON/XOFF flow control the manual allows; never part of an answer.
    if (b == 0x11 || b == 0x13) continue;
    if (b < 0x20 || b > 0x7E) {
      bad_ = true;
      continue;
    }
    if (line_.size() >= kMaxLine) {
      too_long_ = true;
      continue;
    }
    line_.push_back(static_cast<char>(b));
  }
}

namespace {
bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}
bool starts_with_i(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && iequals(s.substr(0, prefix.size()), prefix);
}
}  // namespace

ReplyKind classify(std::string_view line) {
  if (iequals(line, "OK")) return ReplyKind::ok;
  if (line.size() == 1 && std::string_view{"pfhtwx"}.find(line[0]) != std::string_view::npos) return ReplyKind::async;
  for (const std::string_view e : {"Unknown command", "Invalid parameter", "Command not available",
                                   "Overtemperature", "Flash defect"})
    if (starts_with_i(line, e)) return ReplyKind::error;
  return ReplyKind::data;
}

std::optional<std::int32_t> parse_integer(std::string_view text) {
  while (!text.empty() && text.front() == ' ') text.remove_prefix(1);
  while (!text.empty() && text.back() == ' ') text.remove_suffix(1);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max()) return std::nullopt;
  return static_cast<std::int32_t>(v);
}

namespace {
bool is_bits(std::string_view t, std::size_t n) {
  if (t.size() != n) return false;
  for (const char c : t)
    if (c != '0' && c != '1') return false;
  return true;
}
}  // namespace

std::optional<Status> parse_status(std::string_view text) {
  if (!is_bits(text, 7)) return std::nullopt;
  return Status{text[0] == '1', text[3] == '1', text[4] == '1'};
}

std::optional<FaultStatus> parse_fault_status(std::string_view text) {
  if (!is_bits(text, 4)) return std::nullopt;
  return FaultStatus{text[0] == '1', text[1] == '1', text[3] == '1'};
}

std::string describe(const FaultStatus& f) {
  std::string s;
  auto add = [&](std::string_view w) {
    if (!s.empty()) s += ", ";
    s += w;
  };
  if (f.overtemperature) add("overtemperature");
  if (f.current_limiting) add("current limiting");
  if (f.overvoltage) add("overvoltage");
  return s.empty() ? "no fault" : s;
}

expected<Request, RequestError> parse_request(std::string_view line) {
  std::string s;
  for (const char c : line)
    if (c != ' ') s.push_back(c);
  if (s.empty()) return unexpected(RequestError::empty);
  Request r;
  std::size_t i = 0;
  if (std::isdigit(static_cast<unsigned char>(s[0]))) {
    int node = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
      node = node * 10 + (s[i] - '0');
      if (node > 255) return unexpected(RequestError::bad_syntax);
      ++i;
    }
    r.node = node;
  }
  while (i < s.size() && std::isalpha(static_cast<unsigned char>(s[i])))
    r.name.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(s[i++]))));
  if (r.name.empty()) return unexpected(RequestError::bad_syntax);
  if (i < s.size()) {
    const std::string_view arg{s.data() + i, s.size() - i};
    long long v = 0;
    const char* first = arg.data();
    if (*first == '+') ++first;
    const auto [end, ec] = std::from_chars(first, arg.data() + arg.size(), v);
    if (ec == std::errc::result_out_of_range) return unexpected(RequestError::argument_out_of_range);
    if (ec != std::errc{} || end != arg.data() + arg.size()) return unexpected(RequestError::bad_syntax);
    if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
      return unexpected(RequestError::argument_out_of_range);
    r.argument = static_cast<std::int32_t>(v);
  }
  return r;
}

}  // namespace skytrack::gimbal::faulhaber
