// Issue 6, process faults: the payload is killed (SIGKILL, no clean exit) and restarted mid-session with the
// same config and key. The ground station (the real gcs library in the test process, operator_station.hpp)
// goes on without a restart and sees telemetry again; a signed uplink frame captured before the kill and
// replayed to the restarted payload is refused (its replay state survived); the signing timestamps on both
// sides of the restart only go up.
#include <gtest/gtest.h>

#include <csignal>

#include "skytrack/test/counters.hpp"
#include "operator_station.hpp"
#include "skytrack/protocol/replay_state.hpp"
#include "skytrack/shared/udp.hpp"

using namespace std::chrono_literals;
using namespace skytrack;
using namespace skytrack::test;
namespace msg = skytrack::protocol::msg;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::uint16_t kPitchYaw = std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_PITCHYAW);

bool near_deg(const gcs::GimbalView& g, double pitch, double yaw, double tol = 1.0) {
  return std::abs(g.pitch_deg - pitch) < tol && std::abs(g.yaw_deg - yaw) < tol;
}

// Signing timestamps of the signed frames in wire[from, to) going one way (outgoing = the ground
// station's), in wire order, per signing link id.
std::map<std::uint8_t, std::vector<std::uint64_t>> timestamps(const std::vector<WireFrame>& wire, bool outgoing,
                                                              std::size_t from, std::size_t to) {
  std::map<std::uint8_t, std::vector<std::uint64_t>> out;
  for (std::size_t i = from; i < std::min(to, wire.size()); ++i) {
    const auto& w = wire[i];
    if (w.outgoing != outgoing || !w.frame.is_signed()) continue;
    out[w.frame.signature->link_id].push_back(w.frame.signature->timestamp);
  }
  return out;
}

// The signed COMMAND_LONG (DO_GIMBAL_MANAGER_PITCHYAW) the ground station sent since `mark`: what an
// attacker would have recorded.
std::optional<protocol::Frame> sent_pitchyaw(const OperatorStation& op, std::size_t mark) {
  for (std::size_t i = mark; i < op.wire().size(); ++i) {
    const auto& w = op.wire()[i];
    if (auto c = w.frame.as<msg::CommandLong>(); w.outgoing && c && c->command == kPitchYaw) return w.frame;
  }
  return std::nullopt;
}

// Whether, since `from`, the payload's telemetry came back and it answered on the uplink (a TIMESYNC
// round trip through the link).
bool telemetry_and_answers_since(const std::vector<WireFrame>& wire, std::size_t from) {
  bool telemetry = false, answer = false;
  for (std::size_t i = from; i < wire.size(); ++i) {
    if (wire[i].outgoing) continue;
    telemetry = telemetry || wire[i].frame.as<msg::GimbalDeviceAttitudeStatus>().has_value();
    const auto t = wire[i].frame.as<msg::Timesync>();
    answer = answer || (t && t->tc1 != 0);
  }
  return telemetry && answer;
}

// COMMAND_ACKs of DO_GIMBAL_MANAGER_PITCHYAW that came back to the attacker's socket.
int pitchyaw_acks_to(link::UdpTransport& attacker) {
  std::array<std::uint8_t, 2048> buf{};
  protocol::StreamParser parser;
  int acks = 0;
  while (auto n = attacker.read(buf)) {
    if (*n == 0) break;
    parser.feed({buf.data(), *n}, [&](const protocol::Frame& f) {
      if (auto a = f.as<msg::CommandAck>(); a && a->command == kPitchYaw) ++acks;
    });
  }
  return acks;
}

// Signing timestamps: the ground station's strictly increase, and what it sends after the restart is later
// than everything before the kill; the same for what the payload signs on the uplink. The captured frame is
// older than the ground station's last before the kill.
void expect_signing_time_goes_on(const std::vector<WireFrame>& wire, std::size_t at_kill, std::size_t at_restart,
                                 std::uint64_t captured_timestamp) {
  std::uint64_t gcs_last_before = 0;
  for (const bool outgoing : {true, false}) {
    const auto before = timestamps(wire, outgoing, 0, at_kill);
    const auto after = timestamps(wire, outgoing, at_restart, wire.size());
    ASSERT_FALSE(before.empty());
    ASSERT_FALSE(after.empty());
    for (const auto& [link_id, ts] : after) {
      ASSERT_TRUE(before.contains(link_id));
      const auto& old = before.at(link_id);
      const std::uint64_t last_before = *std::max_element(old.begin(), old.end());
      const std::uint64_t first_after = *std::min_element(ts.begin(), ts.end());
      std::cout << "restart: " << (outgoing ? "ground station" : "payload") << " signing link " << int{link_id}
                << ": " << old.size() << " frames before the kill, " << ts.size()
                << " after the restart; last before " << last_before << ", first after " << first_after << " (+"
                << (first_after - last_before) / 100.0 << " ms)\n";
      EXPECT_GT(first_after, last_before) << "a signing timestamp went back across the restart";
      if (outgoing) gcs_last_before = last_before;
    }
  }
  for (const auto& [link_id, ts] : timestamps(wire, true, 0, wire.size())) {
    EXPECT_TRUE(std::is_sorted(ts.begin(), ts.end()) && std::adjacent_find(ts.begin(), ts.end()) == ts.end())
        << "the ground station's timestamps on link " << int{link_id} << " are not strictly increasing";
  }
  EXPECT_LT(captured_timestamp, gcs_last_before);
}

// The restarted payload counted the replay as a replay (not as a stale new stream, not as accepted).
void expect_the_replay_counted_once(Process& payload, int acks_to_attacker) {
  payload.signal(SIGINT);
  ASSERT_TRUE(payload.wait(15s));
  const auto c = uplink_refusals(payload.stderr_text());
  ASSERT_GE(c.accepted, 0) << payload.stderr_text();
  std::cout << "restart: the restarted payload accepted " << c.accepted << " uplink frames; refused replay "
            << c.replay << ", too old " << c.too_old << ", unsigned " << c.unsigned_frames << ", bad signature "
            << c.bad_signature << "; " << acks_to_attacker << " answers to the attacker\n";
  EXPECT_EQ(c.replay, 1) << "the captured frame must be refused as a replay";
  EXPECT_EQ(c.too_old + c.unsigned_frames + c.bad_signature, 0);
  EXPECT_GT(c.accepted, 0);
}

}  // namespace

TEST(EndToEnd, PayloadKilledAndRestartedTheGroundStationReconnectsAndACapturedFrameStaysRefused) {
  SystemOptions o;
  o.seed = 631;
  o.uplink_flags = {"--rate-bps", "57600", "--latency-ms", "20"};
  System sys{o};
  OperatorStation op{operator_config(sys)};
  auto& gs = op.gs();
  ASSERT_TRUE(op.run_until([&] { return gs.view().camera_information && gs.view().link.uplink_up; }, 40s))
      << "no session with the payload:\n" << sys.payload().stderr_text();

  // The operator points the gimbal. Its signed COMMAND_LONG is what an attacker would have recorded.
  const std::size_t mark = op.wire().size();
  const auto point = gs.point_gimbal(-20, 40);
  ASSERT_TRUE(op.run_until([&] { return gs.command_outcome(point).has_value(); }, 10s));
  ASSERT_TRUE(gs.command_outcome(point)->accepted()) << gs.command_outcome(point)->describe();
  const auto captured = sent_pitchyaw(op, mark);
  ASSERT_TRUE(captured && captured->is_signed());
  ASSERT_TRUE(op.run_until([&] { return near_deg(gs.view().gimbal, -20, 40); }, 10s)) << "the gimbal did not get there";
  const auto centre = gs.centre_gimbal();
  ASSERT_TRUE(op.run_until([&] { return gs.command_outcome(centre).has_value(); }, 10s));
  ASSERT_TRUE(gs.command_outcome(centre)->accepted());
  ASSERT_TRUE(op.run_until([&] { return near_deg(gs.view().gimbal, 0, 0); }, 10s));
  // The session goes on long enough for the payload to have saved its replay state (it does every save_period).
  op.run_for(3 * protocol::ReplayState::save_period);

  // --- the fault: the payload is killed with no chance to save anything; the pass-through stalls (so the
  // attacker is first after the reboot, for certain) and the payload is started again with the same config
  // and key ---
  sys.payload().signal(SIGKILL);
  const MonoTime killed = op.now();
  const auto code = sys.payload().wait(10s);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 128 + SIGKILL);
  op.run_for(200ms);  // whatever the dead process had in flight reaches the ground station
  sys.link("link-up").signal(SIGSTOP);
  const std::size_t at_kill = op.wire().size();
  sys.start_payload();
  ASSERT_TRUE(op.run_until([&] { return sys.payload().stderr_text().find("signing required") != std::string::npos; }, 30s))
      << sys.payload().stderr_text();  // its uplink socket is bound from here on
  const std::size_t at_restart = op.wire().size();
  const MonoTime restarted = op.now();

  // The attacker replays the captured frame straight into the restarted payload's uplink port, ahead of anything
  // the ground station sends; then the pass-through comes back.
  link::UdpOptions ao;
  ao.bind = *link::resolve_ipv4("127.0.0.1", 0);
  ao.remote = *link::resolve_ipv4("127.0.0.1", sys.payload_uplink_port());
  auto attacker = std::move(*link::UdpTransport::open(ao));
  ASSERT_TRUE(attacker->write(captured->raw_bytes()).has_value());
  sys.link("link-up").signal(SIGCONT);

  // (a) the same ground station sees telemetry again and gets answers on the uplink, without a restart.
  ASSERT_TRUE(op.run_until([&] { return telemetry_and_answers_since(op.wire(), at_restart) && gs.payload_seen(); }, 30s))
      << sys.payload().stderr_text();
  const MonoTime back = op.now();
  std::cout << "restart: payload killed, restarted in " << ms_between(killed, restarted)
            << " ms (its uplink bound), telemetry and uplink answers back at the same ground station "
            << ms_between(killed, back) << " ms after the kill\n";

  // (b) the replay changed nothing: no answer to it, the gimbal stays where the new process started it.
  op.run_for(3s);
  const auto after_restart = attitudes(op.wire(), at_restart);
  ASSERT_GT(after_restart.size(), 10U);
  double furthest = 0;  // from where the new process started it, rad
  for (const auto& a : after_restart) furthest = std::max({furthest, std::abs(a.pan), std::abs(a.tilt)});
  std::cout << "restart: after the replay the gimbal stayed within " << furthest / kDeg << " deg of where it started ("
            << after_restart.size() << " attitude reports)\n";
  EXPECT_LT(furthest, 1 * kDeg) << "the replayed gimbal move (-20, 40 deg) was executed";
  const int acks_to_attacker = pitchyaw_acks_to(*attacker);
  EXPECT_EQ(acks_to_attacker, 0) << "the restarted payload answered the replayed command";

  // The operator's own next command is accepted: the kept state holds back only what is old.
  const auto again = gs.point_gimbal(10, -15);
  ASSERT_TRUE(op.run_until([&] { return gs.command_outcome(again).has_value(); }, 10s));
  EXPECT_TRUE(gs.command_outcome(again)->accepted()) << gs.command_outcome(again)->describe();
  EXPECT_TRUE(op.run_until([&] { return near_deg(gs.view().gimbal, 10, -15); }, 10s));

  // (c) the signing time lines went on across the restart; the replay was counted as one.
  expect_signing_time_goes_on(op.wire(), at_kill, at_restart, captured->signature->timestamp);
  expect_the_replay_counted_once(sys.payload(), acks_to_attacker);
}
