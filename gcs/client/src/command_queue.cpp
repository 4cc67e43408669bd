#include "skytrack/gcs/client/command_queue.hpp"

namespace skytrack::gcs {

std::string CommandOutcome::describe() const {
  if (!acked) return "no COMMAND_ACK after " + std::to_string(attempts) + " attempts";
  return std::string{protocol::to_string(static_cast<protocol::MavResult>(result))} + " after " +
         std::to_string(attempts) + (attempts == 1 ? " attempt" : " attempts");
}

CommandId CommandQueue::submit(protocol::msg::CommandLong command, MonoTime /*now*/, MonoTime deadline) {
  const CommandId id = next_id_++;
  command.confirmation = 0;
  pending_.emplace(id, Entry{command, deadline, std::nullopt, false, 0});
  return id;
}

std::vector<protocol::msg::CommandLong> CommandQueue::due(MonoTime now) {
  std::vector<protocol::msg::CommandLong> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Entry& e = it->second;
    if (now >= e.deadline) {
      done_[it->first] = CommandOutcome{false, 0, e.attempts};
      it = pending_.erase(it);
      continue;
    }
    if (!e.in_progress && (!e.last_sent || now - *e.last_sent >= ack_timeout_)) {
      e.command.confirmation = static_cast<std::uint8_t>(std::min(e.attempts, 255));
      e.last_sent = now;
      ++e.attempts;
      out.push_back(e.command);
    }
    ++it;
  }
  return out;
}

std::optional<CommandId> CommandQueue::on_ack(const protocol::msg::CommandAck& ack, std::uint8_t from_component,
                                              MonoTime /*now*/) {
  for (auto it = pending_.begin(); it != pending_.end(); ++it) {
    Entry& e = it->second;
    if (e.command.command != ack.command) continue;
    if (e.command.target_component != 0 && e.command.target_component != from_component) continue;
    if (ack.result == static_cast<std::uint8_t>(protocol::MavResult::IN_PROGRESS)) {
      e.in_progress = true;
      return std::nullopt;
    }
    const CommandId id = it->first;
    done_[id] = CommandOutcome{true, ack.result, e.attempts};
    pending_.erase(it);
    return id;
  }
  return std::nullopt;
}

std::optional<CommandOutcome> CommandQueue::outcome(CommandId id) const {
  if (auto it = done_.find(id); it != done_.end()) return it->second;
  return std::nullopt;
}

}  // namespace skytrack::gcs
