#include <skytrack/gimbal/testing/faulhaber_sim.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace skytrack::gimbal::testing {

FaulhaberSimLine::FaulhaberSimLine(std::unique_ptr<link::Transport> line, std::vector<FaulhaberSimNode> nodes, bool echo,
                                   std::uint32_t seed, MonoTime start)
    : line_{std::move(line)}, echo_{echo}, rng_{seed}, last_{start} {
  for (const auto& o : nodes) {
    Node n;
    n.opt = o;
    n.answer_mode = o.answer_mode;
    n.position = o.start_counts;
    n.loaded = n.target = o.start_counts;
    nodes_[o.node] = n;
  }
}

void FaulhaberSimLine::answer(Node& n, const std::string& text) {
  if (n.behaviour == SimBehaviour::silent) return;
  if (n.behaviour == SimBehaviour::garbage) {
    std::uniform_int_distribution<int> len(2, 12);
    std::uniform_int_distribution<int> byte(0, 255);
    const int k = len(rng_);
    for (int i = 0; i < k; ++i) {
      auto b = static_cast<std::uint8_t>(byte(rng_));
      if (b == '\r' || b == '\n') b = 0x07;
      tx_.push_back(b);
    }
    tx_.push_back('\r');
    tx_.push_back('\n');
    return;
  }
  tx_.insert(tx_.end(), text.begin(), text.end());
  tx_.push_back('\r');
  tx_.push_back('\n');
}

void FaulhaberSimLine::execute(Node& n, const faulhaber::Request& r, bool may_answer) {
  const auto ok = [&] {
    if (may_answer && n.answer_mode == 2) answer(n, "OK");
  };
  const auto reply = [&](const std::string& t) {
    if (may_answer) answer(n, t);
  };
  const std::string& c = r.name;
  if (c == "ANSW" && r.argument && *r.argument >= 0 && *r.argument <= 2) {
    n.answer_mode = *r.argument;
    ok();
  } else if (c == "EN" && !r.argument) {
    n.enabled = true;
    ok();
  } else if (c == "DI" && !r.argument) {
    n.enabled = false;
    n.target = static_cast<std::int32_t>(std::lround(n.position));
    ok();
  } else if (c == "LA" && r.argument) {
    n.loaded = *r.argument;
    ok();
  } else if (c == "LR" && r.argument) {
    n.loaded = n.target + *r.argument;
    ok();
  } else if (c == "M" && !r.argument) {
    if (!n.enabled) {
      reply("Command not available");
      return;
    }
    n.target = n.loaded;
    ++n.moves;
    ok();
  } else if ((c == "SP" || c == "V") && r.argument) {
    ok();
  } else if (c == "POS" && !r.argument) {
    reply(std::to_string(std::lround(n.position)));
  } else if (c == "TPOS" && !r.argument) {
    reply(std::to_string(n.target));
  } else if (c == "GST" && !r.argument) {
    const bool reached = std::lround(n.position) == n.target;
    std::string s = "1000000";
    s[3] = n.enabled ? '1' : '0';
    s[4] = reached ? '1' : '0';
    reply(s);
  } else if (c == "GFS" && !r.argument) {
    std::string s = "0000";
    s[0] = n.faults.overtemperature ? '1' : '0';
    s[1] = n.faults.current_limiting ? '1' : '0';
    s[3] = n.faults.overvoltage ? '1' : '0';
    reply(s);
  } else if (c == "ANSW" || c == "LA" || c == "LR" || c == "SP" || c == "V") {
    reply("Invalid parameter");
  } else {
    reply("Unknown command");
  }
}

void FaulhaberSimLine::handle_line(const std::string& line) {
  const auto req = faulhaber::parse_request(line);
  if (!req) return;  // a real controller stays quiet on what it cannot read
  if (req->node == faulhaber::kBroadcast) {
    // Every drive executes; only a lone drive may answer without colliding.
    const bool lone = nodes_.size() == 1;
    for (auto& [id, n] : nodes_) {
      ++n.requests;
      if (lone && echo_ && n.behaviour == SimBehaviour::normal) answer(n, line);
      execute(n, *req, lone);
    }
    return;
  }
  auto it = nodes_.find(req->node);
  if (it == nodes_.end()) return;
  Node& n = it->second;
  ++n.requests;
  if (echo_ && n.behaviour == SimBehaviour::normal) answer(n, line);
  execute(n, *req, true);
}

void FaulhaberSimLine::move_to(MonoTime now) {
  const double dt = std::max(0.0, seconds_between(last_, now));
  last_ = now;
  for (auto& [id, n] : nodes_) {
    if (!n.enabled) continue;
    const double step = n.opt.max_speed_cps * dt;
    const double err = n.target - n.position;
    n.position += std::clamp(err, -step, step);
  }
}

void FaulhaberSimLine::step(MonoTime now) {
  std::lock_guard lock{mutex_};
  std::array<std::uint8_t, 256> buf{};
  for (int i = 0; i < 16; ++i) {
    auto r = line_->read(buf);
    if (!r || *r == 0) break;
    for (std::size_t k = 0; k < *r; ++k) {
      const char ch = static_cast<char>(buf[k]);
      if (ch == '\r' || ch == '\n') {
        if (!rx_.empty()) handle_line(rx_);
        rx_.clear();
      } else if (rx_.size() < 128) {
        rx_.push_back(ch);
      }
    }
  }
  move_to(now);
  while (!tx_.empty()) {
    auto w = line_->write(tx_);
    if (!w || *w == 0) break;
    tx_.erase(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(*w));
  }
}

void FaulhaberSimLine::set_behaviour(int node, SimBehaviour b) {
  std::lock_guard lock{mutex_};
  nodes_.at(node).behaviour = b;
}

void FaulhaberSimLine::set_faults(int node, const faulhaber::FaultStatus& f) {
  std::lock_guard lock{mutex_};
  nodes_.at(node).faults = f;
}

void FaulhaberSimLine::power_cycle(int node) {
  std::lock_guard lock{mutex_};
  Node& n = nodes_.at(node);
  n.enabled = false;
  n.answer_mode = n.opt.answer_mode;
  n.target = n.loaded = static_cast<std::int32_t>(std::lround(n.position));
}

std::int32_t FaulhaberSimLine::position(int node) const {
  std::lock_guard lock{mutex_};
  return static_cast<std::int32_t>(std::lround(nodes_.at(node).position));
}
std::int32_t FaulhaberSimLine::target(int node) const {
  std::lock_guard lock{mutex_};
  return nodes_.at(node).target;
}
bool FaulhaberSimLine::enabled(int node) const {
  std::lock_guard lock{mutex_};
  return nodes_.at(node).enabled;
}
std::uint32_t FaulhaberSimLine::requests(int node) const {
  std::lock_guard lock{mutex_};
  return nodes_.at(node).requests;
}
std::uint32_t FaulhaberSimLine::moves(int node) const {
  std::lock_guard lock{mutex_};
  return nodes_.at(node).moves;
}

}  // namespace skytrack::gimbal::testing
