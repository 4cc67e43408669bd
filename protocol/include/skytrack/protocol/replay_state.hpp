#pragma once
// Receivers' replay state (each signed stream's last timestamp), kept across restarts: a peer that forgot
// it would accept, once, any signed frame captured less than 60 s before it restarted (on the payload a
// gimbal move, a stop, a template; on the ground station a telemetry or frame replay). Loaded before the
// links start, saved every second while frames are accepted and on destruction (a clean exit), so after a
// crash only the frames of the last second before it could be replayed. One file per receive path beside
// the signing state: `<stem>.<link>-streams`.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <skytrack/protocol/signing.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/shared/expected.hpp>

namespace skytrack::protocol {

class ReplayState {
 public:
  struct Stream {
    std::string link;              // "uplink", "downlink", ...: names the file
    Verifier* verifier = nullptr;  // must outlive the ReplayState
  };
  static constexpr std::chrono::seconds save_period{1};

  // Loads each verifier's file (a missing file is a first start) and starts the save timer; errors name the
  // file and what is wrong with it.
  [[nodiscard]] static expected<std::unique_ptr<ReplayState>, std::string> open(const std::filesystem::path& stem,
                                                                                std::vector<Stream> streams,
                                                                                link::EventLoop& loop);
  ~ReplayState();
  ReplayState(const ReplayState&) = delete;
  ReplayState& operator=(const ReplayState&) = delete;

  // Writes the files of the verifiers that accepted signed frames since their last save.
  void save();
  [[nodiscard]] std::uint64_t failed_saves() const { return failed_saves_; }

 private:
  struct Kept {
    Stream stream;
    std::filesystem::path file;
    std::uint64_t saved_at_accepted = 0;  // the verifier's accepted_signed count at the last save
  };
  ReplayState(std::vector<Kept> kept, link::EventLoop& loop) : kept_{std::move(kept)}, loop_{loop} {}

  std::vector<Kept> kept_;
  link::EventLoop& loop_;
  link::TimerId timer_{};
  std::uint64_t failed_saves_ = 0;
};

}  // namespace skytrack::protocol
