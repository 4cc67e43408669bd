// The GroundStation under test with no sockets: what it sends is kept in `out`, a FakeClock is stepped
// by hand (run_for ticks it every 10 ms). Shared by the test_ground_station*.cpp files; in a named
// namespace so that every file's TEST_F(Station, ...) uses the same fixture class (GoogleTest checks it).
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <utility>
#include <vector>

#include "skytrack/gcs/client/ground_station.hpp"

namespace skytrack::gcs::station_test {
using namespace std::chrono_literals;
namespace msg = protocol::msg;

inline constexpr std::uint8_t kCamera = std::to_underlying(protocol::MavComponent::CAMERA);
inline constexpr std::uint8_t kGimbal = std::to_underlying(protocol::MavComponent::GIMBAL);
inline constexpr std::uint16_t kStopTracking = std::to_underlying(protocol::MavCmd::CAMERA_STOP_TRACKING);

class Station : public ::testing::Test {
 protected:
  Station() {
    gs.set_sink([this](const protocol::Message& m, link::Priority p) { out.push_back({m, p}); });
  }
  template <class M>
  std::vector<M> sent() const {
    std::vector<M> v;
    for (const auto& [m, p] : out) {
      if (const auto* x = std::get_if<M>(&m)) v.push_back(*x);
    }
    return v;
  }
  void run_for(std::chrono::milliseconds d) {
    for (auto t = 0ms; t < d; t += 10ms) {
      clock.advance(10ms);
      gs.tick();
    }
  }
  void heartbeat_from_payload() {
    msg::Heartbeat hb;
    hb.type = std::to_underlying(protocol::MavType::CAMERA);
    gs.on_message(hb, 1, kCamera);
  }
  FakeClock clock;
  GcsConfig config;
  GroundStation gs{config, clock};
  std::vector<std::pair<protocol::Message, link::Priority>> out;
};

}  // namespace skytrack::gcs::station_test
