#pragma once
// The CAN transport seam for the CANopen backend: whole classic CAN frames, the real
// `struct can_frame` of <linux/can.h>, moved without blocking. Two implementations:
//  - InProcessCanNetwork: a bus in memory for functional tests; every frame one endpoint sends is
//    delivered to every other endpoint (as on a wire), in order; thread-safe.
//  - SocketCAN (open_socketcan): a PF_CAN/CAN_RAW socket on a real or virtual interface; built when
//    SKYTRACK_WITH_SOCKETCAN is on (SKYTRACK_GIMBAL_SOCKETCAN defined).
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/interface.hpp>

namespace skytrack::gimbal {

enum class CanErrorCode : std::uint8_t { unsupported, open_failed, io_error, bad_frame, overflow };
[[nodiscard]] constexpr std::string_view to_string(CanErrorCode c) {
  switch (c) {
    case CanErrorCode::unsupported: return "SocketCAN not available";
    case CanErrorCode::open_failed: return "open failed";
    case CanErrorCode::io_error: return "i/o error";
    case CanErrorCode::bad_frame: return "bad frame";
    case CanErrorCode::overflow: return "receive queue overflow";
  }
  return "?";
}
struct CanError {
  CanErrorCode code = CanErrorCode::io_error;
  int sys_errno = 0;
  std::string what;
};

class CanBus : public Interface {
 public:
  // Queues one frame for sending; a full transmit queue is an error (the caller retries later).
  [[nodiscard]] virtual expected<void, CanError> send(const can_frame& frame) = 0;
  // The next received frame, or nullopt when none is waiting. Never blocks.
  [[nodiscard]] virtual expected<std::optional<can_frame>, CanError> receive() = 0;
  [[nodiscard]] virtual int fd() const { return -1; }
};

// Builds a data frame with an 11-bit identifier.
[[nodiscard]] can_frame make_frame(std::uint32_t cob_id, std::initializer_list<std::uint8_t> data);

class InProcessCanNetwork {
 public:
  InProcessCanNetwork() = default;
  InProcessCanNetwork(const InProcessCanNetwork&) = delete;
  InProcessCanNetwork& operator=(const InProcessCanNetwork&) = delete;
  // A new node on the bus. The network must outlive its endpoints.
  [[nodiscard]] std::unique_ptr<CanBus> open_endpoint();
  [[nodiscard]] std::uint64_t frames_sent() const;

 private:
  class Endpoint;
  friend class Endpoint;
  void deliver(const Endpoint* from, const can_frame& f);
  void detach(const Endpoint* e);
  mutable std::mutex mutex_;
  std::vector<Endpoint*> endpoints_;
  std::uint64_t frames_sent_ = 0;
};

// A CAN_RAW socket bound to `interface` (e.g. "vcan0"), non-blocking. Without SocketCAN support in
// the build or the kernel it returns an error saying so (errno 97 EAFNOSUPPORT on this build host).
[[nodiscard]] expected<std::unique_ptr<CanBus>, CanError> open_socketcan(const std::string& interface);

}  // namespace skytrack::gimbal
