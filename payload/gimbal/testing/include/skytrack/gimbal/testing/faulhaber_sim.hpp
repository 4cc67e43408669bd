#pragma once
// A simulated FAULHABER RS232 line for functional tests: one or more controllers (nodes) sharing a
// byte transport (the master side of a pty), answering the way the firmware does: ANSW, EN, DI,
// LA, LR, M, POS, GST, GFS, SP, V; "OK" confirmations in answer mode 2; "Unknown command" etc.;
// optional echo; the position moving toward the target at a maximum speed. Each node can be made
// silent (stops answering) or to answer garbage (random bytes, seeded) at any time.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include <skytrack/gimbal/faulhaber_protocol.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/transport.hpp>

namespace skytrack::gimbal::testing {

enum class SimBehaviour : std::uint8_t { normal, silent, garbage };

struct FaulhaberSimNode {
  int node = 1;
  double max_speed_cps = 20000.0;  // counts per second
  std::int32_t start_counts = 0;
  int answer_mode = 1;             // firmware default: answers to queries only
};

class FaulhaberSimLine {
 public:
  FaulhaberSimLine(std::unique_ptr<link::Transport> line, std::vector<FaulhaberSimNode> nodes, bool echo,
                   std::uint32_t seed, MonoTime start);
  // Reads what arrived, answers, moves the motors to `now`. Thread-safe.
  void step(MonoTime now);

  void set_behaviour(int node, SimBehaviour b);
  void set_faults(int node, const faulhaber::FaultStatus& f);
  void power_cycle(int node);  // disabled, answer mode back to default, position kept
  [[nodiscard]] std::int32_t position(int node) const;
  [[nodiscard]] std::int32_t target(int node) const;
  [[nodiscard]] bool enabled(int node) const;
  [[nodiscard]] std::uint32_t requests(int node) const;  // lines addressed to the node
  [[nodiscard]] std::uint32_t moves(int node) const;     // M commands executed

 private:
  struct Node {
    FaulhaberSimNode opt;
    SimBehaviour behaviour = SimBehaviour::normal;
    int answer_mode = 1;
    bool enabled = false;
    double position = 0.0;
    std::int32_t loaded = 0;
    std::int32_t target = 0;
    faulhaber::FaultStatus faults;
    std::uint32_t requests = 0;
    std::uint32_t moves = 0;
  };
  void handle_line(const std::string& line);
  void execute(Node& n, const faulhaber::Request& r, bool answer);
  void answer(Node& n, const std::string& text);
  void move_to(MonoTime now);

  mutable std::mutex mutex_;
  std::unique_ptr<link::Transport> line_;
  std::map<int, Node> nodes_;
  bool echo_;
  std::mt19937 rng_;
  std::string rx_;
  std::vector<std::uint8_t> tx_;
  MonoTime last_;
};

}  // namespace skytrack::gimbal::testing
