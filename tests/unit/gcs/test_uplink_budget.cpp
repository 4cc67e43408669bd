// The uplink budget (issue 12): what the ground station may put on a slow pass-through, by class.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <utility>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/gcs/client/ground_station.hpp"
#include "skytrack/gcs/client/uplink_budget.hpp"
#include "skytrack/protocol/messages.hpp"

namespace skytrack::gcs {
namespace {
using namespace std::chrono_literals;

UplinkBudget budget_at(double bps) {
  LinkSection links;
  links.uplink_bits_per_second = bps;
  return UplinkBudget{links, UplinkBudgetSection{}, true};
}

double ms(std::chrono::nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }

TEST(UplinkBudget, ATemplateChunkHoldsA2400LineAtMostMaxQueueS) {
  const auto slow = budget_at(2400);
  // 0.5 s at 2400 bit/s, 10 bits a byte = 120 bytes; less 32 of framing, signature and chunk header.
  EXPECT_EQ(slow.chunk_size(), 88);
  EXPECT_LE(ms(slow.wire_time(slow.chunk_size() + 32U)), 500.0);
  EXPECT_EQ(budget_at(57600).chunk_size(), 200);  // the protocol's largest where the line is fast
}

TEST(UplinkBudget, TheJoystickRateIsCappedByItsShare) {
  // A signed GIMBAL_MANAGER_SET_MANUAL_CONTROL is 48 bytes: 480 bits; 40 % of 2400 bit/s carries two a second.
  EXPECT_EQ(budget_at(2400).setpoint_frame_bytes(), 48U);
  EXPECT_NEAR(ms(budget_at(2400).setpoint_interval(20.0)), 500.0, 0.01);
  EXPECT_NEAR(ms(budget_at(4800).setpoint_interval(20.0)), 250.0, 0.01);
  EXPECT_NEAR(ms(budget_at(57600).setpoint_interval(20.0)), 50.0, 0.01);  // the configured 20 Hz
}

TEST(UplinkBudget, TheSendersQueuesHoldAFractionOfASecond) {
  const auto rl = budget_at(2400).limiter();
  EXPECT_EQ(rl.bits_per_second, 2400);
  EXPECT_EQ(rl.bits_per_byte, 10U);
  EXPECT_EQ(rl.transfer_queue_bytes, 120U);
  EXPECT_EQ(rl.bulk_queue_bytes, 120U);
  EXPECT_EQ(rl.bucket_depth_bytes, 12U);  // a burst of a tenth of that: the line is fed as it empties
  EXPECT_EQ(rl.setpoint_queue_frames, 1U);
  EXPECT_DOUBLE_EQ(rl.min_share[link::index(link::Priority::command)], 0.0);  // safety: always first
  EXPECT_DOUBLE_EQ(rl.min_share[link::index(link::Priority::transfer)], 0.3);
  EXPECT_DOUBLE_EQ(rl.min_share[link::index(link::Priority::setpoint)], 0.4);
  EXPECT_DOUBLE_EQ(rl.min_share[link::index(link::Priority::bulk)], 0.25);
  EXPECT_TRUE(rl.validate().empty());
}

TEST(UplinkBudget, ACommandIsNotResentWhileItAndItsAnswerMayStillWaitBehindAChunk) {
  // At 2400: a 58-byte signed COMMAND_LONG (242 ms) and a 120-byte chunk (500 ms), both ways.
  EXPECT_EQ(budget_at(2400).ack_timeout(1000ms), 2484ms);
  EXPECT_LE(budget_at(57600).ack_timeout(1000ms), 1110ms);
}

TEST(UplinkBudget, PeriodicRestSlowsDownBelow9600) {
  EXPECT_NEAR(ms(budget_at(2400).rest_period(1s)), 4000.0, 0.01);
  EXPECT_NEAR(ms(budget_at(9600).rest_period(1s)), 1000.0, 0.01);
  EXPECT_NEAR(ms(budget_at(57600).rest_period(1s)), 1000.0, 0.01);
}

TEST(UplinkBudget, StopAndGimbalPointingAreSafetyTheOtherCommandsRest) {
  EXPECT_EQ(command_class(std::to_underlying(protocol::MavCmd::CAMERA_STOP_TRACKING)), UplinkClass::safety);
  EXPECT_EQ(command_class(std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_PITCHYAW)), UplinkClass::safety);
  EXPECT_EQ(command_class(std::to_underlying(protocol::MavCmd::CAMERA_TRACK_POINT)), UplinkClass::rest);
  EXPECT_EQ(command_class(std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE)), UplinkClass::rest);
}

TEST(UplinkBudget, TheMeterReportsEachClassAsAPartOfTheBudget) {
  FakeClock clock;
  ClassMeter meter{5s};
  meter.sample({0, 0, 0, 0}, clock.now());
  clock.advance(2s);
  meter.sample({0, 300, 0, 90}, clock.now());  // 150 and 45 bytes/s
  const auto bps = meter.bits_per_second(10);
  EXPECT_DOUBLE_EQ(bps[1], 1500.0);
  EXPECT_DOUBLE_EQ(bps[3], 450.0);
  EXPECT_EQ(share_line(2400, bps), "stop 0% select 63% stick 0% rest 19%");
}

TEST(GcsConfigBudget, AKeepaliveTheJoysticksShareCannotCarryIsRefusedNamingBothFields) {
  auto c = parse_gcs_config("links: {uplink_bits_per_second: 2400}\n", ".");
  ASSERT_FALSE(c.has_value());
  const auto text = config::to_string(c.error());
  EXPECT_NE(text.find("joystick.keepalive_ms: 300 ms is shorter than the 500 ms between two setpoints"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("watchdogs.setpoint_timeout_ms"), std::string::npos) << text;
  EXPECT_TRUE(parse_gcs_config("links: {uplink_bits_per_second: 2400}\njoystick: {keepalive_ms: 600}\n", "."));
  EXPECT_TRUE(parse_gcs_config("links: {uplink_bits_per_second: 4800}\n", "."));
}

TEST(GcsConfigBudget, SharesMustFitInTheRate) {
  auto c = parse_gcs_config("uplink_budget:\n  shares: {selection: 0.5, joystick: 0.4, rest: 0.3}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(config::to_string(c.error()).find("uplink_budget.shares: add up to 1.20"), std::string::npos)
      << config::to_string(c.error());
  c = parse_gcs_config("uplink_budget: {bits_per_byte: 7}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(config::to_string(c.error()).find("uplink_budget.bits_per_byte"), std::string::npos);
}

}  // namespace
}  // namespace skytrack::gcs

namespace skytrack::gcs {
namespace {

// The GroundStation at 2400 bit/s: every message in its class, the periodic rest slowed, chunks cut small.
class SlowStation : public ::testing::Test {
 protected:
  SlowStation() {
    config.links.uplink_bits_per_second = 2400;
    config.joystick.keepalive_ms = 600;
    gs.emplace(config, clock);
    gs->set_sink([this](const protocol::Message& m, link::Priority p) { out.push_back({m, p}); });
  }
  void run_for(std::chrono::milliseconds d) {
    for (auto t = 0ms; t < d; t += 10ms) {
      clock.advance(10ms);
      gs->tick();
    }
  }
  template <class M>
  std::vector<link::Priority> priorities_of() const {
    std::vector<link::Priority> v;
    for (const auto& [m, p] : out) {
      if (std::holds_alternative<M>(m)) v.push_back(p);
    }
    return v;
  }
  FakeClock clock;
  GcsConfig config;
  std::optional<GroundStation> gs;
  std::vector<std::pair<protocol::Message, link::Priority>> out;
};

TEST_F(SlowStation, EachMessageGoesInItsClass) {
  (void)gs->stop_tracking();
  (void)gs->track_point(0.5, 0.5, 0.1);
  gs->set_manual_rates({0.2, 0.0});
  run_for(100ms);
  std::vector<std::pair<std::uint16_t, link::Priority>> commands;
  for (const auto& [m, p] : out) {
    if (const auto* c = std::get_if<protocol::msg::CommandLong>(&m)) commands.emplace_back(c->command, p);
  }
  using P = link::Priority;
  const auto stop = std::to_underlying(protocol::MavCmd::CAMERA_STOP_TRACKING);
  const auto track = std::to_underlying(protocol::MavCmd::CAMERA_TRACK_POINT);
  EXPECT_NE(std::ranges::find(commands, std::pair{stop, P::command}), commands.end()) << "stop: safety, first";
  EXPECT_NE(std::ranges::find(commands, std::pair{track, P::bulk}), commands.end()) << "other commands: the rest";
  EXPECT_EQ(priorities_of<protocol::msg::GimbalManagerSetManualControl>(), std::vector<P>{P::setpoint});
  for (const auto p : priorities_of<protocol::msg::Heartbeat>()) EXPECT_EQ(p, P::bulk);
}

TEST_F(SlowStation, TimeSyncEveryFourSecondsAndTemplateChunksOneFrameOfHalfASecond) {
  run_for(10000ms);
  EXPECT_EQ(priorities_of<protocol::msg::Timesync>().size(), 3U);  // 0, 4, 8 s (1 Hz at 9600 and faster)
  EXPECT_GE(priorities_of<protocol::msg::Heartbeat>().size(), 10U);
  ASSERT_TRUE(gs->upload_template(transfer::TemplateImage{32, 32, protocol::SkytrackPixelFormat::GREY8,
                                                          std::vector<std::uint8_t>(1024, 7)}));
  std::optional<protocol::msg::SkytrackTemplateChunk> chunk;
  for (int i = 0; i < 3 && !chunk; ++i) {
    if (auto m = gs->next_bulk()) {
      if (const auto* c = std::get_if<protocol::msg::SkytrackTemplateChunk>(&*m)) chunk = *c;
    }
  }
  ASSERT_TRUE(chunk);
  EXPECT_EQ(chunk->data_len, 101);  // no key here, so unsigned: 120 bytes less 12 of framing and 7 of header
}

}  // namespace
}  // namespace skytrack::gcs
