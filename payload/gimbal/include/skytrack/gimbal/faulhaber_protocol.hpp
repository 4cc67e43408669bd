#pragma once
// FAULHABER motion controller RS232 ASCII protocol (MCDC/MCBL 300x, 3564…B CS, "Communication and
// Function Manual"), the controllers of the paper (III.B). Byte layout:
//
//   host → drive   [node digits] COMMAND [argument digits, optional sign] CR
//                   e.g. "2LA-1500\r"  (node 2: load absolute position −1500 counts)
//                   node omitted = every drive on the line; spaces ignored; case-insensitive.
//   drive → host   ANSWER CR LF
//                   query answer:  "-1500\r\n" (POS), "0001100\r\n" (GST), "0000\r\n" (GFS)
//                   ANSW2 command confirmation: "OK\r\n"
//                   errors: "Unknown command", "Invalid parameter", "Command not available",
//                           "Overtemperature - drive disabled"
//                   asynchronous: single letters "p" (notified position reached), "f" (fault), "h",
//                                 "t", "w", "x" (inputs)
//
// Answers carry no node number, so only one request may be outstanding on the line at a time.
// Encoder and parsers touch no file descriptor (STYLE.md 2).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal::faulhaber {

enum class Command : std::uint8_t {
  answer_mode,  // ANSW n   (2: confirm every command with OK or an error string)
  enable,       // EN
  disable,      // DI
  load_absolute,  // LA n   (counts)
  load_relative,  // LR n   (counts)
  move,         // M        (start the motion to the loaded position)
  position,     // POS      → actual position, counts
  status,       // GST      → 7 characters '0'/'1'
  fault_status, // GFS      → 4 characters '0'/'1'
  max_speed,    // SP n     (rpm)
  velocity,     // V n      (rpm, velocity mode)
};
[[nodiscard]] std::string_view mnemonic(Command c);
[[nodiscard]] bool takes_argument(Command c);
[[nodiscard]] bool is_query(Command c);  // answered with data rather than OK

inline constexpr int kBroadcast = -1;  // no node prefix
inline constexpr std::size_t kMaxLine = 64;

// Appends the command's bytes (including the final CR) to `out`.
void encode(int node, Command c, std::optional<std::int32_t> argument, std::vector<std::uint8_t>& out);
[[nodiscard]] std::string encode(int node, Command c, std::optional<std::int32_t> argument = std::nullopt);

// ---- drive → host -------------------------------------------------------------------------------
enum class ReplyKind : std::uint8_t { ok, error, async, data };
struct Reply {
  ReplyKind kind = ReplyKind::data;
  std::string text;  // the line without CR/LF
};

enum class ParseError : std::uint8_t { line_too_long, bad_byte };
[[nodiscard]] constexpr std::string_view to_string(ParseError e) {
  return e == ParseError::line_too_long ? "answer line too long" : "non-ASCII byte in answer";
}

// Splits the byte stream into answer lines (CR LF, or a bare CR or LF), classifies each. A line with
// a non-printable byte or longer than kMaxLine yields one error; the parser resynchronises at the
// next line end.
class ReplyParser {
 public:
  using Item = expected<Reply, ParseError>;
  void feed(std::span<const std::uint8_t> bytes, std::vector<Item>& out);
  void reset();

 private:
  std::string line_;
  bool bad_ = false;
  bool too_long_ = false;
};

[[nodiscard]] ReplyKind classify(std::string_view line);
// Parses a decimal integer answer (POS); nullopt if it is not one or out of int32 range.
[[nodiscard]] std::optional<std::int32_t> parse_integer(std::string_view text);

// GST: position 0 position control active, 3 drive enabled, 4 target reached.
struct Status {
  bool position_mode = false;
  bool enabled = false;
  bool target_reached = false;
};
[[nodiscard]] std::optional<Status> parse_status(std::string_view text);
// GFS: position 0 overtemperature, 1 current limiting, 3 overvoltage.
struct FaultStatus {
  bool overtemperature = false;
  bool current_limiting = false;
  bool overvoltage = false;
  [[nodiscard]] bool any() const { return overtemperature || current_limiting || overvoltage; }
};
[[nodiscard]] std::optional<FaultStatus> parse_fault_status(std::string_view text);
[[nodiscard]] std::string describe(const FaultStatus& f);

// ---- host → drive (used by the simulated controller) -------------------------------------------
struct Request {
  int node = kBroadcast;
  std::string name;  // upper-case mnemonic, e.g. "LA"
  std::optional<std::int32_t> argument;
};
enum class RequestError : std::uint8_t { empty, bad_syntax, argument_out_of_range };
[[nodiscard]] expected<Request, RequestError> parse_request(std::string_view line);

}  // namespace skytrack::gimbal::faulhaber
