#include <skytrack/gimbal/can_bus.hpp>

#include <algorithm>

namespace skytrack::gimbal {

can_frame make_frame(std::uint32_t cob_id, std::initializer_list<std::uint8_t> data) {
  can_frame f{};
  f.can_id = cob_id & CAN_SFF_MASK;
  f.len = static_cast<std::uint8_t>(std::min<std::size_t>(data.size(), CAN_MAX_DLEN));
  std::copy_n(data.begin(), f.len, f.data);
  return f;
}

class InProcessCanNetwork::Endpoint final : public CanBus {
 public:
  explicit Endpoint(InProcessCanNetwork& net) : net_{net} {}
  ~Endpoint() override { net_.detach(this); }
  [[nodiscard]] expected<void, CanError> send(const can_frame& frame) override {
    if (frame.len > CAN_MAX_DLEN) return unexpected(CanError{CanErrorCode::bad_frame, 0, "data length above 8"});
    net_.deliver(this, frame);
    return {};
  }
  [[nodiscard]] expected<std::optional<can_frame>, CanError> receive() override {
    std::lock_guard lock{net_.mutex_};
    if (overflowed_) {
      overflowed_ = false;
      return unexpected(CanError{CanErrorCode::overflow, 0, "in-process endpoint dropped frames"});
    }
    if (queue_.empty()) return std::optional<can_frame>{};
    can_frame f = queue_.front();
    queue_.pop_front();
    return std::optional<can_frame>{f};
  }
  // Called with the network's mutex held.
  void push(const can_frame& f) {
    if (queue_.size() >= kQueueLimit) {
      overflowed_ = true;
      return;
    }
    queue_.push_back(f);
  }

 private:
  static constexpr std::size_t kQueueLimit = 4096;  // like a socket's receive buffer
  InProcessCanNetwork& net_;
  std::deque<can_frame> queue_;
  bool overflowed_ = false;
};

std::unique_ptr<CanBus> InProcessCanNetwork::open_endpoint() {
  auto e = std::make_unique<Endpoint>(*this);
  std::lock_guard lock{mutex_};
  endpoints_.push_back(e.get());
  return e;
}

std::uint64_t InProcessCanNetwork::frames_sent() const {
  std::lock_guard lock{mutex_};
  return frames_sent_;
}

void InProcessCanNetwork::deliver(const Endpoint* from, const can_frame& f) {
  std::lock_guard lock{mutex_};
  ++frames_sent_;
  for (Endpoint* e : endpoints_)
    if (e != from) e->push(f);
}

void InProcessCanNetwork::detach(const Endpoint* e) {
  std::lock_guard lock{mutex_};
  std::erase(endpoints_, e);
}

#if !defined(SKYTRACK_GIMBAL_SOCKETCAN)
expected<std::unique_ptr<CanBus>, CanError> open_socketcan(const std::string& interface) {
  return unexpected(CanError{CanErrorCode::unsupported, 0,
                             "this build has no SocketCAN support (SKYTRACK_WITH_SOCKETCAN=OFF); cannot open " + interface});
}
#endif

}  // namespace skytrack::gimbal
