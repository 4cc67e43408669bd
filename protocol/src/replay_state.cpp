#include <skytrack/protocol/replay_state.hpp>

namespace skytrack::protocol {

expected<std::unique_ptr<ReplayState>, std::string> ReplayState::open(const std::filesystem::path& stem,
                                                                     std::vector<Stream> streams,
                                                                     link::EventLoop& loop) {
  std::vector<Kept> kept;
  for (auto& s : streams) {
    if (s.verifier == nullptr) continue;
    std::filesystem::path file = stem;
    file += "." + s.link + "-streams";
    if (auto ok = s.verifier->load_state(file); !ok) {
      return unexpected(file.string() + ": " + std::string{to_string(ok.error())});
    }
    const std::uint64_t accepted = s.verifier->stats().accepted_signed;
    kept.push_back({std::move(s), std::move(file), accepted});
  }
  auto self = std::unique_ptr<ReplayState>(new ReplayState(std::move(kept), loop));
  ReplayState* raw = self.get();
  self->timer_ = loop.call_every(save_period, [raw] { raw->save(); });
  return self;
}

ReplayState::~ReplayState() {
  loop_.cancel(timer_);
  save();
}

void ReplayState::save() {
  for (auto& k : kept_) {
    const std::uint64_t accepted = k.stream.verifier->stats().accepted_signed;
    if (accepted == k.saved_at_accepted) continue;
    if (k.stream.verifier->save_state(k.file)) {
      k.saved_at_accepted = accepted;
    } else {
      ++failed_saves_;
    }
  }
}

}  // namespace skytrack::protocol
