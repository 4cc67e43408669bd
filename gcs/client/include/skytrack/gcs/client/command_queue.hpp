#pragma once
// COMMAND_LONG with retries (reference 2.2): the first send has confirmation 0; with no COMMAND_ACK
// after ack_timeout it is sent again with confirmation + 1, until an ACK or the command's deadline.
// IN_PROGRESS acks keep it waiting (no resend) until the final ack. Pure: time passed in.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "skytrack/protocol/messages.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

using CommandId = std::uint32_t;

struct CommandOutcome {
  bool acked = false;           // false: timed out
  std::uint8_t result = 0;      // MAV_RESULT when acked
  int attempts = 0;
  [[nodiscard]] bool accepted() const { return acked && result == 0; }
  [[nodiscard]] std::string describe() const;  // "MAV_RESULT_ACCEPTED after 2 attempts" / "no COMMAND_ACK ..."
};

class CommandQueue {
 public:
  explicit CommandQueue(std::chrono::milliseconds ack_timeout) : ack_timeout_{ack_timeout} {}

  // Queues a command; the first send is returned by due() right away.
  CommandId submit(protocol::msg::CommandLong command, MonoTime now, MonoTime deadline);
  // The sends due now (first sends and retries).
  [[nodiscard]] std::vector<protocol::msg::CommandLong> due(MonoTime now);
  // Matches an ack (by command id and sender component) to the oldest pending command.
  // Returns the finished command, if any.
  std::optional<CommandId> on_ack(const protocol::msg::CommandAck& ack, std::uint8_t from_component, MonoTime now);
  [[nodiscard]] std::optional<CommandOutcome> outcome(CommandId id) const;
  [[nodiscard]] bool pending(CommandId id) const { return pending_.contains(id); }
  [[nodiscard]] std::size_t pending_count() const { return pending_.size(); }

 private:
  struct Entry {
    protocol::msg::CommandLong command;
    MonoTime deadline;
    std::optional<MonoTime> last_sent;
    bool in_progress = false;
    int attempts = 0;
  };
  std::chrono::milliseconds ack_timeout_;
  CommandId next_id_ = 1;
  std::map<CommandId, Entry> pending_;
  std::map<CommandId, CommandOutcome> done_;
};

}  // namespace skytrack::gcs
