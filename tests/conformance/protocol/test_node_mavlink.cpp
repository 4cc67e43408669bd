// Conformance against node-mavlink (see peer.js): frames we encode, standard and ours, signed and not, are
// decoded and signature-checked by it; frames it encodes are decoded and verified by us; unsigned frames
// of both are byte-identical except for node-mavlink's length-0 quirk on all-zero payloads.
#include <gtest/gtest.h>

#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/parser.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/test/paths.hpp>
#include <skytrack/test/process.hpp>

#include <json_codec.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace skytrack::protocol {
namespace {

using tools::Json;
using namespace std::chrono_literals;

std::optional<std::filesystem::path> find_node() { return test::find_on_path("node"); }

std::string hex_of(const SigningKey& key) {
  static constexpr char digits[] = "0123456789abcdef";
  std::string out;
  for (const auto b : key.bytes()) {
    out.push_back(digits[b >> 4]);
    out.push_back(digits[b & 0xF]);
  }
  return out;
}

std::vector<Json> json_lines(const std::string& text) {
  std::vector<Json> out;
  std::stringstream in{text};
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) out.push_back(Json::parse(line));
  }
  return out;
}

// node-mavlink gives floats as the exact double of the float, 64-bit integers as strings; we print the
// float's shortest form: equal when both are the same float.
void expect_same_value(const Json& ours, const Json& theirs, const std::string& what) {
  if (ours.is_array()) {
    ASSERT_TRUE(theirs.is_array()) << what;
    ASSERT_EQ(ours.size(), theirs.size()) << what;
    for (std::size_t i = 0; i < ours.size(); ++i) expect_same_value(ours[i], theirs[i], what + "[" + std::to_string(i) + "]");
  } else if (ours.is_null()) {
    EXPECT_TRUE(theirs.is_null()) << what << " " << theirs;
  } else if (ours.is_number_float()) {
    ASSERT_TRUE(theirs.is_number()) << what << " " << theirs;
    EXPECT_EQ(static_cast<float>(ours.get<double>()), static_cast<float>(theirs.get<double>())) << what;
  } else if (ours.is_number() && theirs.is_string()) {
    EXPECT_EQ(ours.dump(), theirs.get<std::string>()) << what;
  } else if (ours.is_number() && theirs.is_number()) {
    EXPECT_EQ(static_cast<double>(ours.get<double>()), theirs.get<double>()) << what;
  } else {
    EXPECT_EQ(ours, theirs) << what;
  }
}

// One message of every kind we send, with values in every field group (so truncation cuts little).
std::vector<Message> samples() {
  std::vector<Message> out;
  msg::Heartbeat hb;
  hb.type = static_cast<std::uint8_t>(MavType::CAMERA);
  hb.autopilot = static_cast<std::uint8_t>(MavAutopilot::INVALID);
  hb.system_status = static_cast<std::uint8_t>(MavState::ACTIVE);
  hb.custom_mode = 0xDEADBEEF;
  out.emplace_back(hb);
  msg::CommandLong cmd;
  cmd.command = static_cast<std::uint16_t>(MavCmd::CAMERA_TRACK_RECTANGLE);
  cmd.param1 = 0.25F;
  cmd.param2 = 0.5F;
  cmd.param3 = 0.375F;
  cmd.param4 = 0.625F;
  cmd.param7 = -1.5F;
  cmd.target_system = 1;
  cmd.target_component = 100;
  cmd.confirmation = 2;
  out.emplace_back(cmd);
  msg::CommandAck ack;
  ack.command = 512;
  ack.result = static_cast<std::uint8_t>(MavResult::IN_PROGRESS);
  ack.progress = 40;
  ack.result_param2 = -7;
  ack.target_system = 255;
  ack.target_component = 190;
  out.emplace_back(ack);
  msg::GimbalDeviceAttitudeStatus att;
  att.time_boot_ms = 123456;
  att.q = {0.9F, 0.1F, -0.2F, 0.3F};
  att.angular_velocity_z = std::nanf("");
  att.flags = 16 | 64;
  att.failure_flags = 0;
  att.delta_yaw = 0.5F;
  att.gimbal_device_id = 154;
  out.emplace_back(att);
  msg::ParamValue pv;
  wire::set_text(pv.param_id, "TRK_THRESHOLD");
  pv.param_value = 0.9F;
  pv.param_type = static_cast<std::uint8_t>(MavParamType::REAL32);
  pv.param_count = 12;
  pv.param_index = 3;
  out.emplace_back(pv);
  msg::Statustext st;
  st.severity = static_cast<std::uint8_t>(MavSeverity::WARNING);
  wire::set_text(st.text, "target lost, searching the whole frame (coasting 15)");
  out.emplace_back(st);
  msg::GimbalManagerSetManualControl mc;
  mc.target_system = 1;
  mc.target_component = 154;
  mc.pitch_rate = -0.25F;
  mc.yaw_rate = 0.75F;
  mc.pitch = std::nanf("");
  mc.yaw = std::nanf("");
  out.emplace_back(mc);
  msg::CameraTrackingImageStatus cts;
  cts.tracking_status = static_cast<std::uint8_t>(CameraTrackingStatusFlags::ACTIVE);
  cts.tracking_mode = static_cast<std::uint8_t>(CameraTrackingMode::RECTANGLE);
  cts.rec_top_x = 0.1F;
  cts.rec_bottom_y = 0.8F;
  cts.camera_device_id = 0;
  out.emplace_back(cts);
  msg::SkytrackTrackSelection sel;
  sel.target_system = 1;
  sel.target_component = 100;
  sel.request_id = 42;
  sel.frame_id = 987654;
  sel.x = 300;
  sel.y = 200;
  sel.width = 36;
  sel.height = 22;
  sel.frame_width = 1280;
  sel.frame_height = 720;
  out.emplace_back(sel);
  msg::SkytrackSelectionResult res;
  res.request_id = 42;
  res.frame_id = 987654;
  res.result = static_cast<std::uint8_t>(SkytrackSelectionStatus::ACCEPTED);
  res.target_system = 255;
  res.target_component = 190;
  out.emplace_back(res);
  msg::SkytrackTemplateBegin begin;
  begin.target_system = 1;
  begin.target_component = 100;
  begin.transfer_id = 9;
  begin.width = 64;
  begin.height = 64;
  begin.pixel_format = static_cast<std::uint8_t>(SkytrackPixelFormat::GREY8);
  begin.byte_count = 4096;
  begin.crc32 = 0xCBF43926;
  begin.chunk_size = 200;
  begin.chunk_count = 21;
  begin.flags = 1;
  out.emplace_back(begin);
  msg::SkytrackTemplateChunk chunk;
  chunk.transfer_id = 9;
  chunk.chunk_index = 20;
  chunk.data_len = 96;
  for (std::size_t i = 0; i < 96; ++i) chunk.data[i] = static_cast<std::uint8_t>(i * 7 + 1);
  out.emplace_back(chunk);
  msg::SkytrackTemplateAck tack;
  tack.transfer_id = 9;
  tack.status = static_cast<std::uint8_t>(SkytrackTransferStatus::IN_PROGRESS);
  tack.received_count = 18;
  tack.base_index = 2;
  tack.missing = {0x05, 0x80};
  tack.target_system = 255;
  tack.target_component = 190;
  out.emplace_back(tack);
  msg::SkytrackTrackerStatus ts;
  ts.time_usec = 1767225600123456ULL;
  ts.frame_id = 4242;
  ts.state = static_cast<std::uint8_t>(SkytrackTrackerState::TRACKING);
  ts.x = 640.25F;
  ts.y = 360.75F;
  ts.box_width = 36;
  ts.box_height = 22;
  ts.score = 0.97F;
  ts.rotation_deg = 30;
  ts.scale = 1;
  ts.window_width = 120;
  ts.velocity_x = -3.5F;
  ts.sigma_y = 1.25F;
  ts.latency_ms = 33.3F;
  ts.mode = static_cast<std::uint8_t>(SkytrackMode::OPERATOR);
  ts.template_source = 1;
  out.emplace_back(ts);
  msg::SkytrackFrameChunk fc;
  fc.frame_id = 4242;
  fc.capture_time_usec = 1767225600000001ULL;
  fc.byte_count = 5000;
  fc.chunk_index = 3;
  fc.chunk_count = 22;
  fc.width = 640;
  fc.height = 360;
  fc.data_len = 230;
  for (std::size_t i = 0; i < 230; ++i) fc.data[i] = static_cast<std::uint8_t>(255 - i);
  out.emplace_back(fc);
  msg::SkytrackLinkStats ls;
  ls.time_boot_ms = 60000;
  ls.link = 0;
  ls.rx_good = 1000;
  ls.rx_lost = 12;
  ls.rx_rejected = 3;
  ls.tx_queue_bytes = 512;
  out.emplace_back(ls);
  return out;
}

class NodeMavlink : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto node = find_node();
    if (!node) GTEST_SKIP() << "skipped: node (Node.js) is not on PATH; tools/setup-debian.sh installs it";
    const auto conformance = test::source_dir() / "tests/conformance";
    if (!std::filesystem::exists(conformance / "node_modules/node-mavlink/package.json")) {
      GTEST_SKIP() << "skipped: node-mavlink is not installed; run tools/setup-debian.sh (npm install in "
                   << conformance << ")";
    }
    node_ = *node;
    peer_ = conformance / "protocol/peer.js";
    ASSERT_TRUE(std::filesystem::exists(SKYTRACK_DIALECT_JSON)) << SKYTRACK_DIALECT_JSON;
  }

  test::RunResult peer(std::vector<std::string> args, const std::string& stdin_text = {}) {
    std::vector<std::string> argv{node_.string(), peer_.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    auto r = test::run(argv, 120s, stdin_text);
    EXPECT_FALSE(r.timed_out);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  }

  std::filesystem::path node_;
  std::filesystem::path peer_;
  SigningKey key_ = SigningKey::from_passphrase("skytrack conformance");
  FakeClock clock_;
};

TEST_F(NodeMavlink, DecodesAndVerifiesWhatWeEncode) {
  auto signer = Signer::create(key_, 7, clock_);
  ASSERT_TRUE(signer.has_value());
  Encoder plain{1, 100};
  Encoder signing{1, 100, &*signer};
  std::string bytes;
  std::vector<Frame> sent;
  for (const auto& m : samples()) {
    for (Encoder* enc : {&plain, &signing}) {
      const auto f = enc->encode(m);
      bytes.append(reinterpret_cast<const char*>(f.bytes.data()), f.size);
      sent.push_back(*decode_frame(f.span()));
    }
  }
  test::TempDir dir;
  std::ofstream{dir / "ours.bin", std::ios::binary} << bytes;
  const auto r = peer({"decode", SKYTRACK_DIALECT_JSON, hex_of(key_), (dir / "ours.bin").string()});
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), sent.size()) << r.err;
  EXPECT_EQ(Json::parse(r.err)["invalid"], 0);
  for (std::size_t i = 0; i < sent.size(); ++i) {
    const Json ours = tools::frame_to_json(sent[i]);
    const Json& theirs = lines[i];
    const std::string what = ours["name"].get<std::string>() + (sent[i].is_signed() ? " (signed)" : "");
    EXPECT_EQ(theirs["msgid"], sent[i].msgid) << what;
    EXPECT_EQ(theirs["seq"], sent[i].seq) << what;
    EXPECT_EQ(theirs["len"], sent[i].payload_len) << what;
    EXPECT_EQ(theirs["signed"], sent[i].is_signed()) << what;
    if (sent[i].is_signed()) {
      EXPECT_EQ(theirs["signature_ok"], true) << what;
      EXPECT_EQ(theirs["link_id"], 7) << what;
      EXPECT_EQ(theirs["timestamp"], sent[i].signature->timestamp) << what;
    }
    for (const auto& [name, value] : ours["fields"].items()) {
      ASSERT_TRUE(theirs["fields"].contains(name)) << what << "." << name;
      expect_same_value(value, theirs["fields"][name], what + "." + name);
    }
  }
}

TEST_F(NodeMavlink, WeDecodeAndVerifyWhatItEncodes) {
  // A signing time stream the Verifier accepts as fresh: node-mavlink stamps whole milliseconds and does not
  // increment per packet (reference quirk 2), so each line gets its own millisecond.
  const auto base_ms = static_cast<std::int64_t>(to_unix_us(clock_.wall_now()) / 1000);
  std::string spec;
  std::vector<Json> lines;
  std::uint8_t seq = 0;
  for (const auto& m : samples()) {
    const auto payload = serialize_message(m);
    Frame f;
    f.msgid = message_id(m);
    std::copy_n(payload.bytes.begin(), payload.size, f.payload.begin());
    const Json fields = tools::frame_to_json(f)["fields"];
    for (const bool sign : {false, true}) {
      Json line;
      line["name"] = tools::frame_to_json(f)["name"];
      line["header"] = {{"sysid", 1}, {"compid", 154}, {"seq", seq}, {"signed", sign}, {"link_id", 2},
                        {"timestamp_ms", base_ms + seq}};
      line["fields"] = fields;
      lines.push_back(line);
      ++seq;
    }
  }
  // node-mavlink quirks worth meeting: MAVLink 1 (its default) and an all-zero payload sent with length 0.
  lines.push_back(Json::parse(R"({"name":"HEARTBEAT","header":{"version":1,"sysid":1,"compid":1,"seq":200},
                                  "fields":{"type":2,"autopilot":3,"base_mode":81,"custom_mode":4,"system_status":4}})"));
  lines.push_back(Json::parse(R"({"name":"PARAM_REQUEST_LIST","header":{"sysid":255,"compid":190,"seq":201},
                                  "fields":{}})"));
  for (const auto& l : lines) spec += l.dump() + "\n";

  const auto r = peer({"encode", SKYTRACK_DIALECT_JSON, hex_of(key_)}, spec);
  StreamParser parser;
  std::vector<Frame> got;
  parser.feed({reinterpret_cast<const std::uint8_t*>(r.out.data()), r.out.size()},
              [&](const Frame& f) { got.push_back(f); });
  parser.finish();
  while (auto f = parser.next()) got.push_back(*f);
  ASSERT_EQ(got.size(), lines.size());
  EXPECT_EQ(parser.stats().bad_crc, 0U);
  EXPECT_EQ(parser.stats().garbage_bytes, 0U);
  EXPECT_EQ(parser.stats().lost, 0U);

  Verifier verifier{key_, SigningPolicy::require_signed, clock_};
  for (std::size_t i = 0; i < got.size(); ++i) {
    const Json& want = lines[i];
    const Json ours = tools::frame_to_json(got[i]);
    const std::string what = want["name"].get<std::string>() + " #" + std::to_string(i);
    EXPECT_EQ(ours["name"], want["name"]) << what;
    EXPECT_EQ(got[i].seq, want["header"]["seq"]) << what;
    const bool sign = want["header"].value("signed", false);
    EXPECT_EQ(got[i].is_signed(), sign) << what;
    if (sign) {
      const auto ok = verifier.check(got[i]);
      EXPECT_TRUE(ok.has_value()) << what << ": " << to_string(ok.error());
    }
    for (const auto& [name, value] : want["fields"].items()) expect_same_value(value, ours["fields"][name], what + "." + name);
    // Unsigned MAVLink 2 frames: node-mavlink and we produce the same bytes.
    if (!sign && got[i].version == 2 && got[i].payload_len > 0) {
      const auto info = find_message(got[i].msgid);
      const auto again = encode_frame(FrameHeader{got[i].sysid, got[i].compid, got[i].seq}, info->id, info->crc_extra,
                                      std::span{got[i].payload}.first(info->max_len));
      EXPECT_TRUE(std::equal(again.span().begin(), again.span().end(), got[i].raw_bytes().begin(),
                             got[i].raw_bytes().end()))
          << what << ": node-mavlink's bytes differ from ours";
    }
  }
  EXPECT_EQ(got[got.size() - 2].version, 1);
  EXPECT_EQ(got.back().payload_len, 0) << "node-mavlink's length-0 quirk";
  EXPECT_EQ(verifier.stats().accepted_signed, samples().size());
}

}  // namespace
}  // namespace skytrack::protocol
