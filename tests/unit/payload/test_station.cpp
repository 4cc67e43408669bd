// The payload station with no sockets: typed messages in, what it sends (link, component, message) out,
// a FakeClock stepped by hand, and the real frame loop (simulated camera and gimbal, stepped here) behind
// it — so a selection or an uploaded template goes the whole way to the tracker and back.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <skytrack/camera/camera.hpp>
#include <skytrack/gimbal/factory.hpp>
#include <skytrack/payload/station.hpp>
#include <skytrack/payload/tunables.hpp>
#include <skytrack/protocol/wire.hpp>
#include <skytrack/test/mav_messages.hpp>
#include <skytrack/transfer/template_upload.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;
namespace msg = protocol::msg;

using skytrack::test::kGcsComponent;
using skytrack::test::kGcsSystem;
const ReplyTo kFromUplink{LinkId::uplink, kGcsSystem, kGcsComponent};

struct Sent {
  LinkId link;
  Component from;
  protocol::Message message;
  link::Priority priority;
};

// The simulated camera and gimbal, made once for all tests (building the sim's world is the slow part);
// each test gets its own frame loop, parameters and station in front of them.
struct World {
  World() {
    auto d = gimbal::make_driver(gimbal::GimbalConfig{}, clock.now());
    EXPECT_TRUE(d.has_value());
    driver = std::move(*d);
    camera::CameraOptions o;
    o.pacing = camera::Pacing::fast;
    auto c = camera::open_camera("sim:", o, clock);
    EXPECT_TRUE(c.has_value());
    cam = std::move(*c);
  }
  FakeClock clock;
  std::unique_ptr<gimbal::GimbalDriver> driver;
  std::unique_ptr<camera::Camera> cam;
};

World& world() {
  static World w;
  return w;
}

class Station : public ::testing::Test {
 protected:
  Station() {
    FrameLoopSettings fs;
    fs.frames_hz = 0;
    frames = std::make_unique<FrameLoop>(fs, *world().cam, *world().driver, clock, stats, [this](LoopEvent e) {
      loop_events.push_back(std::move(e));
    });
    EXPECT_FALSE(add_tunables(params, gimbal::ControlParams{}, tracking::Params::defaults(),
                              [](const std::string&, double) {}, [](const tracking::Params&) {})
                     .has_value());
    make_station(StationSettings{});
  }
  void make_station(StationSettings settings) {
    station = std::make_unique<PayloadStation>(std::move(settings), clock, *frames, params, world().driver->capabilities(),
                                               std::make_shared<spdlog::logger>(
                                                   "station", std::make_shared<spdlog::sinks::null_sink_mt>()));
    station->set_sink([this](LinkId l, Component from, const protocol::Message& m, link::Priority p) {
      sent.push_back({l, from, m, p});
    });
  }
  template <class M>
  std::vector<std::pair<LinkId, M>> sent_of() const {
    std::vector<std::pair<LinkId, M>> v;
    for (const auto& s : sent) {
      if (const auto* m = std::get_if<M>(&s.message)) v.emplace_back(s.link, *m);
    }
    return v;
  }
  std::vector<std::string> status_texts(LinkId link) const {
    std::vector<std::string> v;
    for (const auto& [l, t] : sent_of<msg::Statustext>()) {
      if (l == link) v.emplace_back(protocol::wire::text(t.text));
    }
    return v;
  }
  // Steps the frame loop (a frame each) and hands its events to the station, like main's event loop.
  void step_frames(int n) {
    for (int i = 0; i < n; ++i) {
      (void)frames->step();
      clock.advance(33ms);
      for (auto& e : std::exchange(loop_events, {})) station->on_loop_event(std::move(e));
      station->tick();
    }
  }
  void tick_for(std::chrono::milliseconds d) {
    for (auto t = 0ms; t < d; t += 10ms) {
      clock.advance(10ms);
      station->tick();
    }
  }
  void heartbeat_from_gcs() {
    msg::Heartbeat hb;
    hb.type = std::to_underlying(protocol::MavType::GCS);
    station->on_message(hb, kFromUplink);
  }

  FakeClock& clock = world().clock;
  LoopStats stats;
  std::vector<LoopEvent> loop_events;
  std::unique_ptr<FrameLoop> frames;
  ParamTable params;
  std::unique_ptr<PayloadStation> station;
  std::vector<Sent> sent;
};

TEST(Addressing, OurSystemOrBroadcastAndTheComponentsTheMessageIsFor) {
  const Identity id{1, 100, 154};
  EXPECT_TRUE(addressed_to_us(1, 100, id, Addressee::camera));
  EXPECT_TRUE(addressed_to_us(1, 0, id, Addressee::camera));
  EXPECT_TRUE(addressed_to_us(0, 0, id, Addressee::camera));
  EXPECT_FALSE(addressed_to_us(2, 100, id, Addressee::camera));
  EXPECT_FALSE(addressed_to_us(1, 154, id, Addressee::camera)) << "parameters are the camera's";
  EXPECT_TRUE(addressed_to_us(1, 154, id, Addressee::camera_or_gimbal));
  EXPECT_FALSE(addressed_to_us(1, 1, id, Addressee::camera_or_gimbal)) << "the autopilot's";
}

msg::ParamSet param_set(std::uint8_t target_component, const std::string& name, float value) {
  msg::ParamSet ps;
  ps.target_system = 1;
  ps.target_component = target_component;
  protocol::wire::set_text(ps.param_id, name);
  ps.param_value = value;
  return ps;
}

TEST_F(Station, AnUnknownParameterIsRefusedAtOnceOnBothLinksByName) {
  station->on_message(param_set(100, "TRK_ZNCC_THRESH", 0.9f), kFromUplink);
  EXPECT_TRUE(sent_of<msg::ParamValue>().empty()) << "there is no value to echo";
  const auto up = status_texts(LinkId::uplink);
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0], "param refused: TRK_ZNCC_THRESH: unknown parameter");
  EXPECT_EQ(status_texts(LinkId::downlink), up);
}

TEST_F(Station, AParameterSetIsEchoedOnItsLinkAndTheDownlink) {
  station->on_message(param_set(0, "TRK_THRESH", 0.8f), kFromUplink);
  const auto v = sent_of<msg::ParamValue>();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].first, LinkId::uplink);
  EXPECT_EQ(v[1].first, LinkId::downlink);
  EXPECT_EQ(protocol::wire::text(v[0].second.param_id), "TRK_THRESH");
  EXPECT_FLOAT_EQ(v[0].second.param_value, 0.8f);
  EXPECT_NEAR(*params.value("TRK_THRESH"), 0.8, 1e-6);
}

TEST_F(Station, MessagesForAnotherSystemOrComponentAreNotAnswered) {
  msg::ParamRequestList list;
  list.target_system = 2;
  station->on_message(list, kFromUplink);
  list.target_system = 1;
  list.target_component = 154;  // the gimbal has no parameters of its own
  station->on_message(list, kFromUplink);
  msg::CommandLong c;
  c.target_system = 1;
  c.target_component = 1;  // the autopilot
  c.command = std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE);
  c.param1 = static_cast<float>(msg::CameraInformation::ID);
  station->on_message(c, kFromUplink);
  EXPECT_TRUE(sent.empty());
  list.target_component = 100;
  station->on_message(list, kFromUplink);
  EXPECT_EQ(sent_of<msg::ParamValue>().size(), params.count());
}

TEST_F(Station, ARequestedMessageIsAckedAndSentOnTheLinkOfTheRequest) {
  msg::CommandLong c;
  c.target_system = 1;
  c.target_component = 100;
  c.command = std::to_underlying(protocol::MavCmd::REQUEST_MESSAGE);
  c.param1 = static_cast<float>(msg::CameraInformation::ID);
  station->on_message(c, ReplyTo{LinkId::downlink, kGcsSystem, kGcsComponent});
  const auto acks = sent_of<msg::CommandAck>();
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].first, LinkId::downlink);
  EXPECT_EQ(acks[0].second.result, std::to_underlying(protocol::MavResult::ACCEPTED));
  EXPECT_EQ(acks[0].second.target_system, kGcsSystem);
  const auto info = sent_of<msg::CameraInformation>();
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].first, LinkId::downlink);
}

TEST_F(Station, AGroundStationThatGoesSilentIsReportedLost) {
  heartbeat_from_gcs();
  EXPECT_TRUE(station->ground_station_up());
  tick_for(2500ms);
  EXPECT_TRUE(station->ground_station_up());
  tick_for(1000ms);
  EXPECT_FALSE(station->ground_station_up());
  const auto texts = status_texts(LinkId::uplink);
  ASSERT_EQ(texts.size(), 2u);
  EXPECT_EQ(texts[0], "ground station connected");
  EXPECT_EQ(texts[1], "link lost");
}

TEST_F(Station, TheUplinkGetsHeartbeatsAndTheSummaryOncePerSecond) {
  tick_for(3000ms);
  std::size_t up = 0;
  for (const auto& [link, hb] : sent_of<msg::Heartbeat>()) up += link == LinkId::uplink;
  EXPECT_GE(up, 6u) << "camera and gimbal, 3 s";
  EXPECT_LE(up, 8u);
  for (const auto& s : sent) {
    if (s.link == LinkId::uplink && std::holds_alternative<msg::Heartbeat>(s.message)) {
      EXPECT_EQ(s.priority, link::Priority::setpoint) << "heartbeats pass bulk traffic";
    }
  }
}

// How a selection becomes a template: SELECTION → SelectRequest → the frame loop finds the box in the
// frame it names → SelectionDone → SELECTION_RESULT on the link it came from. A repeat gets the answer
// again, and the loop is not asked again.
TEST_F(Station, ASelectionIsAnsweredOnceAndARepeatGetsTheSameAnswer) {
  step_frames(3);
  const auto snap = frames->snapshot();
  ASSERT_TRUE(snap.have_frame);
  msg::SkytrackTrackSelection s;
  s.target_system = 1;
  s.target_component = 100;
  s.request_id = 7;
  s.frame_id = static_cast<std::uint32_t>(snap.frame_id);
  s.x = static_cast<std::uint16_t>(snap.width / 2 - 24);
  s.y = static_cast<std::uint16_t>(snap.height / 2 - 24);
  s.width = 48;
  s.height = 48;
  s.frame_width = static_cast<std::uint16_t>(snap.width);
  s.frame_height = static_cast<std::uint16_t>(snap.height);
  station->on_message(s, kFromUplink);
  step_frames(2);
  auto results = sent_of<msg::SkytrackSelectionResult>();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].first, LinkId::uplink);
  EXPECT_EQ(results[0].second.request_id, 7);
  EXPECT_EQ(results[0].second.target_system, kGcsSystem);
  station->on_message(s, kFromUplink);
  step_frames(2);
  results = sent_of<msg::SkytrackSelectionResult>();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[1].second.result, results[0].second.result);
  std::size_t accepted = 0;
  for (const auto& t : status_texts(LinkId::downlink)) accepted += t.starts_with("template accepted");
  EXPECT_EQ(accepted, results[0].second.result == 0 ? 1u : 0u) << "the repeat must not select again";
}

// An uploaded template: BEGIN and CHUNKs from the real sender, COMPLETE back, the patch to the tracker.
TEST_F(Station, AnUploadedTemplateIsCompletedAndTracked) {
  step_frames(2);
  transfer::TemplateImage img;
  img.width = 24;
  img.height = 16;
  img.format = protocol::SkytrackPixelFormat::GREY8;
  for (int i = 0; i < img.width * img.height; ++i) img.bytes.push_back(static_cast<std::uint8_t>((i * 37) % 251));
  transfer::TemplateSender sender{img, 42, transfer::SenderConfig{}, clock.now()};
  for (int i = 0; i < 200 && sender.state() == transfer::UploadState::InProgress; ++i) {
    while (auto m = sender.next(clock.now())) std::visit([&](const auto& x) { station->on_message(x, kFromUplink); }, *m);
    for (const auto& [link, ack] : sent_of<msg::SkytrackTemplateAck>()) sender.on_ack(ack, clock.now());
    sent.clear();
    clock.advance(10ms);
  }
  EXPECT_EQ(sender.state(), transfer::UploadState::Complete);
  step_frames(2);
  bool applied = false;
  for (const auto& t : status_texts(LinkId::downlink)) applied = applied || t == "template accepted: 24x16 (upload)";
  EXPECT_TRUE(applied);
  EXPECT_NE(frames->snapshot().phase, TrackPhase::idle);
}

// Device role, tracking through the autopilot's gimbal manager (system 1 component 1): each request of the frame
// loop (ManagerPointing) goes out as GIMBAL_MANAGER_SET_PITCHYAW, after a DO_GIMBAL_MANAGER_CONFIGURE taking
// control (-2), which repeats once a second until the manager's COMMAND_ACK accepts it and again after a second
// without requests; the stop is zero rates and a release (-3). Time is the FakeClock's, 33 ms a frame.
class DeviceStation : public Station {
 protected:
  static constexpr ReplyTo kManager{LinkId::uplink, 1, 1};
  DeviceStation() {
    StationSettings s;
    s.gimbal_role = GimbalRole::device;
    s.gimbal_manager = Party{kManager.system, kManager.component};
    make_station(s);
  }
  // `n` requests, a frame apart; what the station sent for them, in order: 'C' take, 'R' release, 'P' request.
  std::string ask(int n, double yaw_rate_rads, bool stop = false) {
    std::string out;
    for (int i = 0; i < n; ++i) {
      sent.clear();
      station->on_loop_event(ManagerPointing{ManualSetpoint{std::nan(""), std::nan(""), 0.0, yaw_rate_rads}, stop});
      for (const auto& x : sent) {
        EXPECT_EQ(x.from, Component::camera) << "the camera is the manager's client";
        EXPECT_EQ(x.link, LinkId::uplink) << "where the manager is";
        if (const auto* c = std::get_if<msg::CommandLong>(&x.message)) {
          EXPECT_EQ(c->command, std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_CONFIGURE));
          EXPECT_EQ(c->param2, c->param1);
          EXPECT_EQ(c->param7, 154.0F) << "our device";
          out += c->param1 == -2.0F ? 'C' : c->param1 == -3.0F ? 'R' : '?';
        } else if (const auto* p = std::get_if<msg::GimbalManagerSetPitchyaw>(&x.message)) {
          EXPECT_EQ(p->target_system, 1);
          EXPECT_EQ(p->target_component, 1);
          EXPECT_EQ(p->gimbal_device_id, 154);
          EXPECT_FLOAT_EQ(p->yaw_rate, static_cast<float>(yaw_rate_rads));
          EXPECT_TRUE(std::isnan(p->yaw));
          out += 'P';
        }
      }
      clock.advance(33ms);
    }
    return out;
  }
  void configure_ack(protocol::MavResult result, const ReplyTo& from = kManager, std::uint8_t to_component = 100) {
    msg::CommandAck a;
    a.command = std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_CONFIGURE);
    a.result = std::to_underlying(result);
    a.target_system = 1;
    a.target_component = to_component;
    station->on_message(a, from);
  }
};

std::string repeat(std::string_view s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST_F(DeviceStation, TakesControlOnceASecondUntilTheManagerAcceptsAndAgainAfterSilenceAndReleasesOnStop) {
  // No answer: the take with the first request and again a second (31 frames) later.
  EXPECT_EQ(ask(32, 0.1), "CP" + repeat("P", 30) + "CP");
  // Answers that are not the manager's to us change nothing: from a ground station, or to another component.
  configure_ack(protocol::MavResult::ACCEPTED, kFromUplink);
  configure_ack(protocol::MavResult::ACCEPTED, kManager, 190);
  configure_ack(protocol::MavResult::DENIED);
  EXPECT_EQ(ask(31, 0.1), repeat("P", 30) + "CP");
  configure_ack(protocol::MavResult::ACCEPTED);
  EXPECT_EQ(ask(61, -0.2), repeat("P", 61)) << "in control: no more takes";
  clock.advance(1500ms);  // no requests for 1.5 s: the manager may have restarted and forgotten us
  EXPECT_EQ(ask(2, 0.1), "CPP");
  configure_ack(protocol::MavResult::ACCEPTED);
  EXPECT_EQ(ask(1, 0.0, true), "PR") << "zero rates, then the release";
  configure_ack(protocol::MavResult::ACCEPTED);  // the release's answer is not control for the next track
  EXPECT_EQ(ask(1, 0.1), "CP");
}

TEST_F(Station, AManagerRolePayloadAsksNoManager) {
  station->on_loop_event(ManagerPointing{ManualSetpoint{std::nan(""), std::nan(""), 0.0, 0.1}, false});
  EXPECT_TRUE(sent.empty());
}

}  // namespace
}  // namespace skytrack::payload
