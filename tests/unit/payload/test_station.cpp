// The payload station with no sockets: typed messages in, what it sends (link, component, message) out,
// a FakeClock stepped by hand, and the real frame loop (simulated camera and gimbal, stepped here) behind
// it — so a selection or an uploaded template goes the whole way to the tracker and back.
#include <gtest/gtest.h>

#include <utility>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include <skytrack/camera/camera.hpp>
#include <skytrack/gimbal/factory.hpp>
#include <skytrack/payload/station.hpp>
#include <skytrack/payload/tunables.hpp>
#include <skytrack/protocol/wire.hpp>
#include <skytrack/transfer/template_upload.hpp>

namespace skytrack::payload {
namespace {

using namespace std::chrono_literals;
namespace msg = protocol::msg;

constexpr std::uint8_t kGcsSystem = 255;
constexpr std::uint8_t kGcsComponent = 190;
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
    station = std::make_unique<PayloadStation>(StationSettings{}, clock, *frames, params, world().driver->capabilities(),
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
  img.format = transfer::PixelFormat::Grey8;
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

}  // namespace
}  // namespace skytrack::payload
