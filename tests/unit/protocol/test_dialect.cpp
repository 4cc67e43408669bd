// The generated dialect against the XML it came from, read here by an independent little scanner (not the
// generator), and the standard messages against the CRC_EXTRA/length table of
// ../shared/reference/mavlink-and-gcs.md section 2 (recomputed there and matched against node-mavlink).
#include <gtest/gtest.h>

#include <skytrack/protocol/crc.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/protocol/registry.hpp>
#include <skytrack/test/paths.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace skytrack::protocol {
namespace {

struct XmlField {
  std::string type;  // element type, without [N]
  std::string name;
  int array_length = 0;
  bool extension = false;
};
struct XmlMessage {
  std::uint32_t id = 0;
  std::string name;
  std::vector<XmlField> fields;
};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in{p};
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string attribute(const std::string& tag, const std::string& key) {
  const auto at = tag.find(" " + key + "=\"");
  if (at == std::string::npos) return {};
  const auto start = at + key.size() + 3;
  return tag.substr(start, tag.find('"', start) - start);
}

// Reads <include>, <message>, <field> and <extensions/> the way the MAVLink XML lays them out.
void scan(const std::filesystem::path& path, std::vector<XmlMessage>& out) {
  const std::string text = read_text(path);
  ASSERT_FALSE(text.empty()) << path;
  for (std::size_t at = text.find("<include>"); at != std::string::npos; at = text.find("<include>", at + 1)) {
    const auto end = text.find("</include>", at);
    scan(path.parent_path() / text.substr(at + 9, end - at - 9), out);
  }
  for (std::size_t at = text.find("<message "); at != std::string::npos; at = text.find("<message ", at + 1)) {
    const auto body_end = text.find("</message>", at);
    const std::string head = text.substr(at, text.find('>', at) - at);
    XmlMessage m;
    m.id = static_cast<std::uint32_t>(std::stoul(attribute(head, "id")));
    m.name = attribute(head, "name");
    const auto ext_at = text.find("<extensions/>", at);
    for (std::size_t f = text.find("<field ", at); f < body_end; f = text.find("<field ", f + 1)) {
      const std::string tag = text.substr(f, text.find('>', f) - f);
      XmlField field;
      field.name = attribute(tag, "name");
      field.type = attribute(tag, "type");
      if (const auto bracket = field.type.find('['); bracket != std::string::npos) {
        field.array_length = std::stoi(field.type.substr(bracket + 1));
        field.type.resize(bracket);
      }
      field.extension = ext_at < f;
      m.fields.push_back(field);
    }
    out.push_back(m);
  }
}

std::size_t element_size(const std::string& type) {
  if (type == "uint64_t" || type == "int64_t" || type == "double") return 8;
  if (type == "uint32_t" || type == "int32_t" || type == "float") return 4;
  if (type == "uint16_t" || type == "int16_t") return 2;
  return 1;
}

std::vector<XmlField> wire_order(const XmlMessage& m) {
  std::vector<XmlField> base;
  std::vector<XmlField> ext;
  for (const auto& f : m.fields) (f.extension ? ext : base).push_back(f);
  std::stable_sort(base.begin(), base.end(),
                   [](const XmlField& a, const XmlField& b) { return element_size(a.type) > element_size(b.type); });
  base.insert(base.end(), ext.begin(), ext.end());
  return base;
}

std::uint16_t crc_text(const std::string& s, std::uint16_t crc) {
  for (const char c : s) crc = crc16_accumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

std::uint8_t crc_extra_of(const XmlMessage& m) {
  std::uint16_t crc = crc_text(m.name + " ", crc16_init);
  for (const auto& f : wire_order(m)) {
    if (f.extension) continue;
    crc = crc_text((f.type == "uint8_t_mavlink_version" ? std::string{"uint8_t"} : f.type) + " ", crc);
    crc = crc_text(f.name + " ", crc);
    if (f.array_length > 0) crc = crc16_accumulate(static_cast<std::uint8_t>(f.array_length), crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

class DialectXml : public ::testing::Test {
 protected:
  void SetUp() override {
    scan(test::source_dir() / "protocol/dialect/skytrack.xml", xml_);
    ASSERT_FALSE(xml_.empty());
  }
  std::vector<XmlMessage> xml_;
};

TEST_F(DialectXml, RegistryHoldsExactlyTheXmlMessages) {
  std::set<std::uint32_t> from_xml;
  for (const auto& m : xml_) from_xml.insert(m.id);
  std::set<std::uint32_t> from_registry;
  for (const auto& m : all_messages()) from_registry.insert(m.id);
  EXPECT_EQ(from_xml, from_registry);
  EXPECT_EQ(xml_.size(), all_messages().size()) << "an id appears twice in the XML";
}

TEST_F(DialectXml, CrcExtraRecomputedFromXmlMatchesTheGeneratedOne) {
  for (const auto& m : xml_) {
    const MessageInfo* info = find_message(m.id);
    ASSERT_NE(info, nullptr) << m.name;
    EXPECT_EQ(info->name, m.name);
    EXPECT_EQ(info->crc_extra, crc_extra_of(m)) << m.name;
  }
}

TEST_F(DialectXml, WireOffsetsAndLengthsRecomputedFromXmlMatchTheRegistry) {
  for (const auto& m : xml_) {
    const MessageInfo* info = find_message(m.id);
    ASSERT_NE(info, nullptr) << m.name;
    std::size_t offset = 0;
    std::size_t min_len = 0;
    for (const auto& f : wire_order(m)) {
      const auto it = std::find_if(info->fields.begin(), info->fields.end(),
                                   [&](const FieldInfo& fi) { return fi.name == f.name; });
      ASSERT_NE(it, info->fields.end()) << m.name << "." << f.name;
      EXPECT_EQ(it->wire_offset, offset) << m.name << "." << f.name;
      EXPECT_EQ(it->array_length, f.array_length) << m.name << "." << f.name;
      EXPECT_EQ(it->extension, f.extension) << m.name << "." << f.name;
      EXPECT_EQ(size_of(it->type), element_size(f.type)) << m.name << "." << f.name;
      offset += element_size(f.type) * static_cast<std::size_t>(std::max(1, f.array_length));
      if (!f.extension) min_len = offset;
    }
    EXPECT_EQ(info->max_len, offset) << m.name;
    EXPECT_EQ(info->min_len, min_len) << m.name;
    EXPECT_LE(offset, 255U) << m.name;
  }
}

TEST_F(DialectXml, OwnMessagesLieInTheSkytrackBlock) {
  for (const auto& m : xml_) {
    if (m.name.starts_with("SKYTRACK_")) {
      EXPECT_GE(m.id, 60200U) << m.name;
      EXPECT_LE(m.id, 60299U) << m.name;
    } else {
      EXPECT_LT(m.id, 60000U) << m.name << " is not ours but sits in a private block";
    }
  }
}

// id -> {CRC_EXTRA, min len, max len}: reference/mavlink-and-gcs.md section 2.
struct Expected {
  std::uint8_t crc_extra;
  std::uint8_t min_len;
  std::uint8_t max_len;
};
const std::map<std::uint32_t, Expected> reference_table{
    {0, {50, 9, 9}},      {2, {137, 12, 12}},    {4, {237, 14, 14}},    {20, {214, 20, 20}},
    {21, {159, 2, 2}},    {22, {220, 25, 25}},   {23, {168, 23, 23}},   {69, {243, 11, 30}},
    {75, {158, 35, 35}},  {76, {152, 33, 33}},   {77, {143, 3, 10}},    {111, {34, 16, 18}},
    {130, {29, 13, 13}},  {131, {223, 255, 255}}, {253, {83, 51, 54}},  {259, {92, 235, 237}},
    {275, {126, 31, 32}}, {280, {70, 33, 33}},   {281, {48, 13, 13}},   {282, {123, 35, 35}},
    {283, {74, 144, 149}}, {285, {137, 40, 49}}, {287, {1, 23, 23}},    {288, {20, 23, 23}},
    // node-mavlink 2.3.0's mavlink-mappings (common.js): the video stream messages and the device setpoint.
    {269, {109, 213, 215}}, {270, {59, 19, 20}}, {284, {99, 32, 32}},
};

TEST(StandardMessages, MatchTheReferenceTable) {
  for (const auto& [id, want] : reference_table) {
    const MessageInfo* info = find_message(id);
    ASSERT_NE(info, nullptr) << "message " << id << " missing from the dialect";
    EXPECT_EQ(info->crc_extra, want.crc_extra) << info->name;
    EXPECT_EQ(info->min_len, want.min_len) << info->name;
    EXPECT_EQ(info->max_len, want.max_len) << info->name;
  }
  std::size_t standard = 0;
  for (const auto& m : all_messages()) standard += m.id < 60000 ? 1 : 0;
  EXPECT_EQ(standard, reference_table.size()) << "a standard message without a reference value";
}

TEST(StandardMessages, PitchyawAndManualControlDifferOnlyInCrcExtra) {
  EXPECT_EQ(msg::GimbalManagerSetPitchyaw::CRC_EXTRA, 1);
  EXPECT_EQ(msg::GimbalManagerSetManualControl::CRC_EXTRA, 20);
  constexpr auto gimbal = std::to_underlying(MavComponent::GIMBAL);
  constexpr auto yaw_lock = std::to_underlying(GimbalManagerFlags::YAW_LOCK);
  const msg::GimbalManagerSetPitchyaw a{
      .target_system = 1, .target_component = gimbal, .flags = yaw_lock, .pitch = -0.5F, .yaw_rate = 0.25F};
  const msg::GimbalManagerSetManualControl b{
      .target_system = 1, .target_component = gimbal, .flags = yaw_lock, .pitch = -0.5F, .yaw_rate = 0.25F};
  const auto wa = a.serialize();
  const auto wb = b.serialize();
  EXPECT_TRUE(std::equal(wa.begin(), wa.end(), wb.begin(), wb.end()));
}

TEST(GeneratedMessages, HeartbeatSerializesInWireOrder) {
  msg::Heartbeat hb;
  hb.type = static_cast<std::uint8_t>(MavType::GIMBAL);
  hb.autopilot = static_cast<std::uint8_t>(MavAutopilot::INVALID);
  hb.system_status = static_cast<std::uint8_t>(MavState::ACTIVE);
  hb.custom_mode = 0x04030201;
  const auto w = hb.serialize();
  const std::array<std::uint8_t, 9> want{0x01, 0x02, 0x03, 0x04, 26, 8, 0, 4, 3};
  EXPECT_EQ(w, want);  // mavlink_version defaults to 3, as mavgen's C library fills it
}

TEST(GeneratedMessages, RoundTripKeepsEveryField) {
  msg::SkytrackTrackerStatus s;
  s.time_usec = 1767225600123456ULL;
  s.frame_id = 77;
  s.state = static_cast<std::uint8_t>(SkytrackTrackerState::COASTING);
  s.x = 321.25F;
  s.y = 99.5F;
  s.score = 0.93F;
  s.window_width = 640;
  s.velocity_y = -12.0F;
  s.latency_ms = 31.5F;
  s.template_source = static_cast<std::uint8_t>(SkytrackTemplateSource::UPLOAD);
  const auto w = s.serialize();
  EXPECT_EQ(msg::SkytrackTrackerStatus::deserialize(w), s);
}

TEST(GeneratedMessages, ShortPayloadIsZeroFilled) {
  msg::CommandAck ack;
  ack.command = std::to_underlying(MavCmd::CAMERA_TRACK_RECTANGLE);
  ack.result = std::to_underlying(MavResult::IN_PROGRESS);
  ack.progress = 40;
  const auto w = ack.serialize();
  const auto cut = msg::CommandAck::deserialize(std::span{w}.first(3));
  EXPECT_EQ(cut.command, std::to_underlying(MavCmd::CAMERA_TRACK_RECTANGLE));
  EXPECT_EQ(cut.result, std::to_underlying(MavResult::IN_PROGRESS));
  EXPECT_EQ(cut.progress, 0);
  const auto empty = msg::CommandAck::deserialize({});
  EXPECT_EQ(empty, msg::CommandAck{});
}

TEST(GeneratedMessages, TextFieldsKeepAllCharsWithoutNul) {
  msg::Statustext t;
  wire::set_text(t.text, std::string(60, 'x'));
  EXPECT_EQ(wire::text(t.text), std::string(50, 'x'));
  wire::set_text(t.text, "lost target");
  EXPECT_EQ(wire::text(t.text), "lost target");
}

TEST(GeneratedMessages, DecodeMessageYieldsTheTypedAlternative) {
  msg::SkytrackTrackSelection sel;
  sel.request_id = 7;
  sel.frame_id = 123456;
  sel.width = 36;
  const auto w = sel.serialize();
  const auto decoded = decode_message(msg::SkytrackTrackSelection::ID, w);
  ASSERT_TRUE(decoded.has_value());
  ASSERT_TRUE(std::holds_alternative<msg::SkytrackTrackSelection>(*decoded));
  EXPECT_EQ(std::get<msg::SkytrackTrackSelection>(*decoded), sel);
  EXPECT_EQ(message_id(*decoded), 60200U);
  EXPECT_FALSE(decode_message(424242, w).has_value());
  const auto p = serialize_message(*decoded);
  EXPECT_EQ(p.size, msg::SkytrackTrackSelection::MAX_LEN);
}

TEST(GeneratedMessages, EnumsKeepTheirXmlNames) {
  EXPECT_EQ(to_string(MavResult::IN_PROGRESS), "MAV_RESULT_IN_PROGRESS");
  EXPECT_EQ(static_cast<int>(MavCmd::CAMERA_TRACK_RECTANGLE), 2005);
  EXPECT_EQ(static_cast<int>(MavlinkDataStreamType::JPEG), 0);
  EXPECT_EQ(to_string(SkytrackTransferStatus::CRC_MISMATCH), "SKYTRACK_TRANSFER_STATUS_CRC_MISMATCH");
}

TEST(Registry, FindsByNameAndId) {
  const MessageInfo* by_name = find_message("GIMBAL_DEVICE_ATTITUDE_STATUS");
  ASSERT_NE(by_name, nullptr);
  EXPECT_EQ(by_name, find_message(285U));
  EXPECT_EQ(find_message("NO_SUCH_MESSAGE"), nullptr);
  EXPECT_EQ(find_message(9999U), nullptr);
  EXPECT_EQ(by_name->fields.front().name, "target_system");  // XML order
}

}  // namespace
}  // namespace skytrack::protocol
