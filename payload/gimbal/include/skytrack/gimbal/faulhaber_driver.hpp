#pragma once
// The `faulhaber-serial` backend: one FAULHABER motion controller per axis on one RS232 line,
// addressed by node number (faulhaber_protocol.hpp). Non-blocking: poll(now) reads what arrived,
// matches it in order to the requests in flight (a batch of up to 4 for one controller), times the
// batch out, and writes the next batch. Each batch needs one poll to send and one to collect, so
// call poll() well above the cycle rate (e.g. every 2–5 ms from the event loop), not once a frame.
//
// Per controller (axis):
//   Init ──ANSW2 OK, EN OK──▶ Ready ──N consecutive timeouts / garbage──▶ Lost
//    ▲                          │ GST says disabled                        │ probed with POS every
//    └──────────────────────────┴──────────────── answers again ───────────┘ retry_ms
// Each cycle (cycle_ms) a Ready controller gets LA<counts> + M when its target changed, then POS;
// every status_every cycles (and after an asynchronous "f") GST and GFS. A Lost controller gets no
// motion commands; command() still steers the other axis and reports DriverError::lost.
// Rate setpoints are integrated into position targets (the controllers run in position mode).
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/drive_axis.hpp>
#include <skytrack/gimbal/driver.hpp>
#include <skytrack/gimbal/faulhaber_protocol.hpp>
#include <skytrack/shared/transport.hpp>

namespace skytrack::gimbal {

namespace detail {
class TargetTracker;
}

class FaulhaberDriver final : public GimbalDriver {
 public:
  FaulhaberDriver(const GimbalConfig& config, std::unique_ptr<link::Transport> transport, MonoTime start);
  ~FaulhaberDriver() override;

  [[nodiscard]] expected<void, DriverError> command(const Setpoint& setpoint) override;
  void poll(MonoTime now) override;
  [[nodiscard]] Attitude attitude() const override;
  [[nodiscard]] Health health() const override;
  [[nodiscard]] const Capabilities& capabilities() const override { return caps_; }

  // Counters for logs and tests.
  struct AxisStats {
    std::uint32_t timeouts = 0;
    std::uint32_t garbage = 0;         // unparsable or mismatched answers
    std::uint32_t error_answers = 0;   // "Unknown command", "Invalid parameter", …
    std::uint32_t moves = 0;           // LA+M pairs confirmed
    std::uint32_t recoveries = 0;      // Lost → answering again
    bool lost = false;
    bool enabled = false;
    std::int32_t position_counts = 0;
  };
  [[nodiscard]] AxisStats stats(Axis a) const;

 private:
  enum class State : std::uint8_t { init, ready, lost };
  struct Request {
    Axis axis;
    faulhaber::Command cmd;
    std::optional<std::int32_t> arg;
    std::string wire;  // without the CR, for echo recognition
  };
  struct AxisCtl {
    FaulhaberAxisConfig cfg;
    State state = State::init;
    bool answer_mode_set = false;
    int consecutive_failures = 0;
    std::string last_failure;
    std::string last_error_answer;
    std::optional<faulhaber::FaultStatus> faults;
    detail::MeasuredPosition measured;
    std::optional<std::int32_t> sent_counts;
    MonoTime next_probe{};
    std::unique_ptr<detail::TargetTracker> tracker;
    AxisStats stats;
  };

  void enqueue(Axis a, faulhaber::Command c, std::optional<std::int32_t> arg = std::nullopt);
  void plan_cycle(MonoTime now);
  void send_next(MonoTime now);
  void flush();
  void read_input(MonoTime now);
  void on_reply(const faulhaber::ReplyParser::Item& item, MonoTime now);
  void on_command_answer(AxisCtl& ax, const Request& req, const faulhaber::Reply& r, MonoTime now);
  void on_query_answer(AxisCtl& ax, const Request& req, const faulhaber::Reply& r, MonoTime now);
  // Takes a POS answer; false when it is a jump no motor can make (a misassigned answer).
  [[nodiscard]] bool take_position(AxisCtl& ax, Axis axis, std::int32_t counts, MonoTime now);
  void on_success(AxisCtl& ax, MonoTime now);
  void on_failure(AxisCtl& ax, std::string why, MonoTime now);
  [[nodiscard]] std::string name(const AxisCtl& ax) const;
  [[nodiscard]] std::int32_t to_counts(const AxisCtl& ax, double rad) const;
  [[nodiscard]] double to_rad(const AxisCtl& ax, std::int32_t counts) const;
  AxisCtl& ctl(Axis a) { return axes_[index(a)]; }

  FaulhaberConfig cfg_;
  Capabilities caps_;
  std::unique_ptr<link::Transport> transport_;
  std::optional<std::string> transport_error_;
  faulhaber::ReplyParser parser_;
  std::vector<faulhaber::ReplyParser::Item> items_;
  std::array<AxisCtl, kAxisCount> axes_;
  std::deque<Request> queue_;
  static constexpr std::size_t kMaxBatch = 4;
  std::deque<Request> in_flight_;  // all for one controller, answered in order
  MonoTime sent_at_{};
  MonoTime quiet_until_{};
  std::vector<std::uint8_t> tx_;
  MonoTime next_cycle_;
  std::uint64_t cycle_count_ = 0;
  bool fault_notified_ = false;
};

}  // namespace skytrack::gimbal
