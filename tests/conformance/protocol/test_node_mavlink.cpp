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

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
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

template <class E>
constexpr auto wire_value(E e) {
  return std::to_underlying(e);
}

// N bytes start, start + step, … (each cut to a byte).
template <std::size_t N>
std::array<std::uint8_t, N> counting_bytes(int start, int step) {
  std::array<std::uint8_t, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<std::uint8_t>(start + step * static_cast<int>(i));
  return out;
}

template <std::size_t N>
std::array<char, N> text(std::string_view value) {
  std::array<char, N> out{};
  wire::set_text(out, value);
  return out;
}

// One message of every kind we send, with values in every field group (so truncation cuts little).
std::vector<Message> samples() {
  constexpr auto camera = wire_value(MavComponent::CAMERA);
  constexpr auto gimbal = wire_value(MavComponent::GIMBAL);
  constexpr auto ground = wire_value(MavComponent::MISSIONPLANNER);
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<Message> out;
  out.emplace_back(msg::Heartbeat{.type = wire_value(MavType::CAMERA), .autopilot = wire_value(MavAutopilot::INVALID),
                                  .custom_mode = 0xDEADBEEF, .system_status = wire_value(MavState::ACTIVE)});
  out.emplace_back(msg::CommandLong{.target_system = 1, .target_component = camera,
                                    .command = wire_value(MavCmd::CAMERA_TRACK_RECTANGLE), .confirmation = 2,
                                    .param1 = 0.25F, .param2 = 0.5F, .param3 = 0.375F, .param4 = 0.625F,
                                    .param7 = -1.5F});
  out.emplace_back(msg::CommandAck{.command = wire_value(MavCmd::REQUEST_MESSAGE),
                                   .result = wire_value(MavResult::IN_PROGRESS), .progress = 40, .result_param2 = -7,
                                   .target_system = 255, .target_component = ground});
  out.emplace_back(msg::GimbalDeviceAttitudeStatus{
      .time_boot_ms = 123456,
      .flags = static_cast<std::uint16_t>(wire_value(GimbalDeviceFlags::YAW_LOCK) |
                                          wire_value(GimbalDeviceFlags::YAW_IN_EARTH_FRAME)),
      .q = {0.9F, 0.1F, -0.2F, 0.3F}, .angular_velocity_z = nan, .delta_yaw = 0.5F, .gimbal_device_id = gimbal});
  out.emplace_back(msg::ParamValue{.param_id = text<16>("TRK_THRESHOLD"), .param_value = 0.9F,
                                   .param_type = wire_value(MavParamType::REAL32), .param_count = 12, .param_index = 3});
  out.emplace_back(msg::Statustext{.severity = wire_value(MavSeverity::WARNING),
                                   .text = text<50>("target lost, searching the whole frame (coasting 15)")});
  out.emplace_back(msg::GimbalManagerSetManualControl{.target_system = 1, .target_component = gimbal, .pitch = nan,
                                                      .yaw = nan, .pitch_rate = -0.25F, .yaw_rate = 0.75F});
  out.emplace_back(msg::CameraTrackingImageStatus{.tracking_status = wire_value(CameraTrackingStatusFlags::ACTIVE),
                                                  .tracking_mode = wire_value(CameraTrackingMode::RECTANGLE),
                                                  .rec_top_x = 0.1F, .rec_bottom_y = 0.8F});
  out.emplace_back(msg::SkytrackTrackSelection{.target_system = 1, .target_component = camera, .request_id = 42,
                                               .frame_id = 987654, .x = 300, .y = 200, .width = 36, .height = 22,
                                               .frame_width = 1280, .frame_height = 720});
  out.emplace_back(msg::SkytrackSelectionResult{.target_system = 255, .target_component = ground, .request_id = 42,
                                                .frame_id = 987654,
                                                .result = wire_value(SkytrackSelectionStatus::ACCEPTED)});
  out.emplace_back(msg::SkytrackTemplateBegin{
      .target_system = 1, .target_component = camera, .transfer_id = 9, .width = 64, .height = 64,
      .pixel_format = wire_value(SkytrackPixelFormat::GREY8), .byte_count = 4096, .crc32 = 0xCBF43926,
      .chunk_size = 200, .chunk_count = 21, .flags = wire_value(SkytrackTemplateFlags::START_TRACKING)});
  msg::SkytrackTemplateChunk chunk{.transfer_id = 9, .chunk_index = 20, .data_len = 96};
  const auto chunk_bytes = counting_bytes<96>(1, 7);
  std::copy(chunk_bytes.begin(), chunk_bytes.end(), chunk.data.begin());
  out.emplace_back(chunk);
  out.emplace_back(msg::SkytrackTemplateAck{.target_system = 255, .target_component = ground, .transfer_id = 9,
                                            .status = wire_value(SkytrackTransferStatus::IN_PROGRESS),
                                            .received_count = 18, .base_index = 2, .missing = {0x05, 0x80}});
  out.emplace_back(msg::SkytrackTrackerStatus{
      .time_usec = 1767225600123456ULL, .frame_id = 4242, .state = wire_value(SkytrackTrackerState::TRACKING),
      .x = 640.25F, .y = 360.75F, .box_width = 36, .box_height = 22, .score = 0.97F, .rotation_deg = 30, .scale = 1,
      .window_width = 120, .velocity_x = -3.5F, .sigma_y = 1.25F, .latency_ms = 33.3F,
      .mode = wire_value(SkytrackMode::OPERATOR), .template_source = wire_value(SkytrackTemplateSource::SELECTION)});
  msg::SkytrackFrameChunk frame{.frame_id = 4242, .capture_time_usec = 1767225600000001ULL, .byte_count = 5000,
                                .chunk_index = 3, .chunk_count = 22, .width = 640, .height = 360, .data_len = 230};
  const auto frame_bytes = counting_bytes<230>(255, -1);
  std::copy(frame_bytes.begin(), frame_bytes.end(), frame.data.begin());
  out.emplace_back(frame);
  out.emplace_back(msg::SkytrackLinkStats{.time_boot_ms = 60000, .link = wire_value(SkytrackLinkId::UPLINK),
                                          .rx_good = 1000, .rx_lost = 12, .rx_rejected = 3, .tx_queue_bytes = 512});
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
