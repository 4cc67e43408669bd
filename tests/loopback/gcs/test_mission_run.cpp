// `skytrack-gcs run` over UDP loopback against the real skytrack-payload (simulated camera and gimbal,
// signed both ways): every example mission, a refused parameter, a payload that is not there, one whose
// uplink is deaf, one that starts late, signing, a bad mission refused before anything is sent, replay.
// Lost and never-answered commands need a payload that misbehaves: those run against the scripted peer
// (gcs_payload_peer --drop-commands).
#include <algorithm>
#include <fstream>
#include <regex>

#include "gcs_harness.hpp"
#include "skytrack/protocol/frame.hpp"
#include "skytrack/protocol/tlog.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

// `session`: the session folder's name in the harness folder (gcs_args() says "session").
template <class Harness>
skytrack::test::RunResult run_mission(const Harness& h, const std::filesystem::path& mission,
                                      std::vector<std::string> extra = {}, const std::string& session = "session") {
  auto argv = h.gcs_args();
  if (auto at = std::find(argv.begin(), argv.end(), "--session"); at != argv.end() && at + 1 != argv.end()) {
    *(at + 1) = (h.dir() / session).string();
  }
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back("run");
  argv.push_back(mission.string());
  return skytrack::test::run(argv, 150s);
}

template <class Harness>
std::filesystem::path write_mission(const Harness& h, const std::string& name, const std::string& text) {
  const auto p = h.dir() / name;
  std::ofstream{p} << text;
  return p;
}

// The seconds the mission runner printed for step `n` ("[n/N] ...: ok (1.23 s)"), or -1.
double step_seconds(const std::string& out, int n) {
  const std::regex line{"\\[" + std::to_string(n) + "/[0-9]+\\][^\\n]*\\(([0-9.]+) s\\)"};
  std::smatch m;
  return std::regex_search(out, m, line) ? std::stod(m[1].str()) : -1.0;
}

std::filesystem::path example(const std::string& name) {
  return skytrack::test::source_dir() / "config" / "missions" / (name + ".yaml");
}

class ExampleMission : public ::testing::TestWithParam<std::string> {};

// A shipped mission that names a parameter or a state the payload does not have fails here.
TEST_P(ExampleMission, SucceedsAgainstTheRealPayload) {
  PayloadHarness h;
  const auto r = run_mission(h, example(GetParam()));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err << h.payload_log();
  EXPECT_NE(r.out.find("mission ok"), std::string::npos) << r.out;
  EXPECT_NE(h.payload_log().find("event: ground station connected"), std::string::npos) << h.payload_log();
  EXPECT_GT(std::filesystem::file_size(h.dir() / "session" / "session.tlog"), 0u);
  EXPECT_NE(slurp(h.dir() / "session" / "events.log").find("mission step 1 ok"), std::string::npos);
}

// demo.yaml runs in DemoUploadsTheStoredTemplate, which looks at more.
INSTANTIATE_TEST_SUITE_P(Gcs, ExampleMission, ::testing::Values("select_centre", "standard_tracking", "sweep", "tune"));

TEST(MissionRun, DemoUploadsTheStoredTemplate) {
  PayloadHarness h;
  const auto r = run_mission(h, example("demo"));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err << h.payload_log();
  EXPECT_NE(r.out.find("mission ok"), std::string::npos) << r.out;
  // config/missions/templates/car.pgm is 36x22: applied by the payload as an upload.
  EXPECT_NE(h.payload_log().find("event: template accepted: 36x22 (upload)"), std::string::npos) << h.payload_log();
  EXPECT_NE(r.out.find("target within 40 px of centre in"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::is_empty(h.dir() / "session" / "frames"));
}

TEST(MissionRun, AnUnknownParameterFailsAtOnceWithThePayloadsReason) {
  PayloadHarness h;
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - wait_for_payload: {timeout_s: 30}\n"
                               "  - set_param: {name: TRK_NO_SUCH, value: 0.5, timeout_s: 20}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("set_param: FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("payload refused TRK_NO_SUCH: unknown parameter"), std::string::npos) << r.out;
  const double took = step_seconds(r.out, 2);
  EXPECT_GE(took, 0.0) << r.out;
  EXPECT_LT(took, 5.0) << "the refusal, not the 20 s timeout, must end the step";
}

TEST(MissionRun, PayloadThatIsNotThereFailsWithinTheTimeout) {
  PayloadHarness h{{.start = false}};
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 3}\n  - hold: {duration_s: 1}\n");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_mission(h, m);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("[1/2] line 2 wait_for_payload: FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no HEARTBEAT"), std::string::npos) << r.out;
  EXPECT_LT(took, 20.0) << "the step must give up at its own timeout";
}

TEST(MissionRun, HeartbeatsWithoutAnswersSayTheUplinkIsSilent) {
  PayloadHarness h{{.deaf_uplink = true}};
  ASSERT_TRUE(h.wait_until_up(std::chrono::seconds{30})) << h.payload_log();
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 4}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("never answered REQUEST_MESSAGE"), std::string::npos) << r.out;
}

TEST(MissionRun, LatePayloadIsStillDiscovered) {
  PayloadHarness h{{.start_delay = 3000ms}};
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 20}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(MissionRun, LostCommandsAreRetriedWithTheConfirmationCounter) {
  PeerHarness h{{"--drop-commands", "3"}};
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - wait_for_payload: {timeout_s: 20}\n"
                               "  - start_tracking: {point: [0.5, 0.5], timeout_s: 10}\n"
                               "  - wait_for_state: {state: TRACKING, timeout_s: 10}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto log = h.peer_log();
  EXPECT_NE(log.find("COMMAND 2004 confirmation=0"), std::string::npos) << log;
  EXPECT_NE(log.find("COMMAND 512 confirmation=0"), std::string::npos) << log;
}

TEST(MissionRun, CommandRefusedNamesTheResult) {
  PeerHarness h{{"--drop-commands", "1000"}};
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - stop_tracking: {timeout_s: 3}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("CAMERA_STOP_TRACKING: no COMMAND_ACK"), std::string::npos) << r.out;
  const auto log = h.peer_log();
  EXPECT_NE(log.find("COMMAND 2010 confirmation=1"), std::string::npos) << log;
  EXPECT_NE(log.find("COMMAND 2010 confirmation=2"), std::string::npos) << log;
}

TEST(MissionRun, BadMissionIsRefusedBeforeAnythingIsSent) {
  PayloadHarness h;
  const auto m = write_mission(h, "bad.yaml", "steps:\n  - wait_for_payload: {timeout_s: 3}\n  - fly: {}\n");
  const auto r = run_mission(h, m);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.yaml:3: steps[1]: unknown step 'fly'"), std::string::npos) << r.err;
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(h.payload_log().find("ground station connected"), std::string::npos) << "something was sent";
}

TEST(MissionRun, SignedUplinkIsAcceptedAndUnsignedRefused) {
  PayloadHarness h;
  EXPECT_EQ(std::filesystem::status(h.key()).permissions() & std::filesystem::perms::all,
            std::filesystem::perms::owner_read | std::filesystem::perms::owner_write)
      << "keygen must write the key owner-only";
  const auto m = write_mission(h, "m.yaml", "steps:\n  - wait_for_payload: {timeout_s: 20}\n");
  const auto signed_run = run_mission(h, m);
  EXPECT_EQ(signed_run.exit_code, 0) << signed_run.out << signed_run.err;
  const auto unsigned_run = run_mission(h, write_mission(h, "m2.yaml", "steps:\n  - wait_for_payload: {timeout_s: 4}\n"),
                                        {"--no-sign"}, "unsigned");
  EXPECT_EQ(unsigned_run.exit_code, 1) << unsigned_run.out << unsigned_run.err;
  EXPECT_NE(unsigned_run.out.find("never answered REQUEST_MESSAGE"), std::string::npos) << unsigned_run.out;
  // The payload's SKYTRACK_LINK_STATS (downlink, still signed and verified) counts the refusals.
  EXPECT_NE(slurp(h.dir() / "unsigned" / "events.log").find("uplink frame(s) (signing)"), std::string::npos)
      << slurp(h.dir() / "unsigned" / "events.log");
}

TEST(MissionRun, ReplayTurnsTheSessionIntoTelemetryAndFrames) {
  PayloadHarness h;
  const auto m = write_mission(h, "m.yaml",
                               "steps:\n  - wait_for_payload: {timeout_s: 20}\n"
                               "  - start_tracking: {rectangle: [0.45, 0.45, 0.55, 0.55]}\n"
                               "  - wait_for_state: {state: TRACKING, timeout_s: 10}\n  - hold: {duration_s: 2}\n");
  const auto run = run_mission(h, m);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto out = h.dir() / "replayed";
  auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "replay",
                                (h.dir() / "session" / "session.tlog").string(), "--csv", (h.dir() / "t.csv").string(),
                                "--frames", out.string()},
                               60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto csv = slurp(h.dir() / "t.csv");
  EXPECT_EQ(csv.rfind("time_unix_us,frame_id,state", 0), 0u);
  EXPECT_NE(csv.find(",TRACKING,"), std::string::npos);
  EXPECT_FALSE(std::filesystem::is_empty(out));
}

// A wall clock stepped back during a session leaves a record older than the one before it: the span is
// the forward steps (1 s + 3 s), not the last record minus the first wrapped around (1.8e13 s).
TEST(Replay, ALogWhoseClockSteppedBackReportsItsSpan) {
  skytrack::test::TempDir dir;
  const auto tlog = dir / "jump.tlog";
  {
    auto w = protocol::TlogWriter::open(tlog);
    ASSERT_TRUE(w.has_value());
    protocol::Encoder enc{1, 100};
    protocol::msg::Heartbeat hb;
    for (const std::uint64_t s : {1000, 1001, 999, 1002}) {
      ASSERT_TRUE(w->write(s * 1'000'000, enc.encode(hb).span()).has_value());
    }
  }
  const auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "replay", tlog.string(),
                                      "--summary"},
                                     30s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("replay: 4 records over 4 s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stepped back 1 time(s)"), std::string::npos) << r.err;
}

TEST(Cli, UnknownOptionIsRefusedByName) {
  auto r = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "run", "--bogus", "x.yaml"}, 30s);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("--bogus"), std::string::npos) << r.out << r.err;
  auto help = skytrack::test::run({skytrack::test::program("skytrack-gcs").string(), "--help"}, 30s);
  EXPECT_EQ(help.exit_code, 0);
  for (const char* word : {"console", "run", "keygen", "replay", "--uplink", "--downlink"}) {
    EXPECT_NE(help.out.find(word), std::string::npos) << word;
  }
}

}  // namespace
}  // namespace skytrack::gcs::test
