#include <gtest/gtest.h>

#include <skytrack/protocol/crc.hpp>
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/messages.hpp>

#include <utility>
#include <vector>

#include "test_support.hpp"

namespace skytrack::protocol {
namespace {

using testing::bytes_of;
using testing::gimbal_heartbeat;
using testing::hex;

// reference/mavlink-and-gcs.md 1.3: the unsigned heartbeat test vector.
TEST(Encode, HeartbeatTestVectorByteForByte) {
  const auto f = encode(gimbal_heartbeat(), FrameHeader{1, 154, 0});
  EXPECT_EQ(bytes_of(f), hex("fd 09 00 00 00 01 9a 00 00 00 | 00 00 00 00 1a 08 00 04 03 | 1a cf"));
}

TEST(Decode, HeartbeatTestVector) {
  const auto bytes = hex("fd 09 00 00 00 01 9a 00 00 00 00 00 00 00 1a 08 00 04 03 1a cf");
  std::size_t consumed = 0;
  const auto f = decode_frame(bytes, &consumed);
  ASSERT_TRUE(f.has_value()) << to_string(f.error());
  EXPECT_EQ(consumed, bytes.size());
  EXPECT_EQ(f->version, 2);
  EXPECT_EQ(f->sysid, 1);
  EXPECT_EQ(f->compid, 154);
  EXPECT_FALSE(f->is_signed());
  const auto hb = f->as<msg::Heartbeat>();
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(*hb, gimbal_heartbeat());
  EXPECT_FALSE(f->as<msg::CommandAck>().has_value());
}

TEST(Encode, TrailingZerosAreCutButNeverByteZero) {
  msg::CommandLong cmd;  // wire order: param1..7, command, target_system, target_component, confirmation
  cmd.param1 = 1.0F;
  const auto f = encode(cmd, FrameHeader{255, 190, 3});
  EXPECT_EQ(f.bytes[1], 4);  // only param1 left
  EXPECT_EQ(f.size, 10U + 4U + 2U);
  const auto back = decode_frame(f.span());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->as<msg::CommandLong>(), cmd);

  const auto zero = encode(msg::ParamRequestList{}, FrameHeader{255, 190, 0});
  EXPECT_EQ(zero.bytes[1], 1);  // an all-zero payload keeps its first byte
  ASSERT_TRUE(decode_frame(zero.span()).has_value());
}

// node-mavlink cuts an all-zero payload to length 0 (reference 7, quirk 1); that must still decode.
TEST(Decode, AcceptsLengthZeroPayloadFromNodeMavlink) {
  const auto bytes = hex("fd 00 00 00 02 01 9a 15 00 00 22 1c");
  const auto f = decode_frame(bytes);
  ASSERT_TRUE(f.has_value()) << to_string(f.error());
  EXPECT_EQ(f->msgid, msg::ParamRequestList::ID);
  EXPECT_EQ(f->payload_len, 0);
  EXPECT_EQ(f->as<msg::ParamRequestList>(), msg::ParamRequestList{});
}

TEST(Decode, ZeroFillsTruncatedExtensions) {
  msg::GimbalDeviceAttitudeStatus s;
  s.q = {1.0F, 0.0F, 0.0F, 0.0F};
  s.flags = std::to_underlying(GimbalDeviceFlags::YAW_LOCK);
  s.target_system = 0;
  const auto f = encode(s, FrameHeader{1, 154, 9});
  EXPECT_LT(f.bytes[1], msg::GimbalDeviceAttitudeStatus::MIN_LEN);
  const auto back = decode_frame(f.span());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->as<msg::GimbalDeviceAttitudeStatus>(), s);
}

TEST(Decode, RejectsBadChecksum) {
  auto bytes = hex("fd 09 00 00 00 01 9a 00 00 00 00 00 00 00 1a 08 00 04 03 1a cf");
  bytes[14] = 0x1b;
  const auto f = decode_frame(bytes);
  ASSERT_FALSE(f.has_value());
  EXPECT_EQ(f.error(), FrameError::bad_crc);
}

TEST(Decode, DropsUnknownIncompatFlags) {
  auto bytes = bytes_of(encode(gimbal_heartbeat(), FrameHeader{1, 154, 0}));
  // Set flag 0x02 and fix the checksum, so only the flag is wrong.
  bytes[2] = 0x02;
  const auto recrc = encode_frame(FrameHeader{1, 154, 0}, 0, 50, gimbal_heartbeat().serialize());
  std::uint16_t crc = crc16_init;
  for (std::size_t i = 1; i < 19; ++i) crc = crc16_accumulate(bytes[i], crc);
  crc = crc16_accumulate(msg::Heartbeat::CRC_EXTRA, crc);
  bytes[19] = static_cast<std::uint8_t>(crc & 0xFF);
  bytes[20] = static_cast<std::uint8_t>(crc >> 8);
  std::size_t consumed = 0;
  const auto f = decode_frame(bytes, &consumed);
  ASSERT_FALSE(f.has_value());
  EXPECT_EQ(f.error(), FrameError::unknown_incompat_flags);
  EXPECT_EQ(consumed, bytes.size());
  EXPECT_EQ(recrc.size, bytes.size());
}

TEST(Decode, ReportsUnknownIdAndIncomplete) {
  auto bytes = bytes_of(encode(gimbal_heartbeat(), FrameHeader{1, 154, 0}));
  EXPECT_EQ(decode_frame(std::span{bytes}.first(15)).error(), FrameError::incomplete);
  EXPECT_EQ(decode_frame(std::span{bytes}.first(5)).error(), FrameError::incomplete);
  bytes[9] = 0x7F;  // msgid 0x7F0000
  EXPECT_EQ(decode_frame(bytes).error(), FrameError::unknown_id);
  bytes[0] = 0x55;
  EXPECT_EQ(decode_frame(bytes).error(), FrameError::bad_magic);
}

TEST(MavlinkOne, EncodesAndDecodes) {
  const auto hb = gimbal_heartbeat();
  const auto f = encode_frame_v1(FrameHeader{1, 1, 42}, msg::Heartbeat::ID, hb.serialize());
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->bytes[0], magic_v1);
  EXPECT_EQ(f->size, 6U + 9U + 2U);
  const auto back = decode_frame(f->span());
  ASSERT_TRUE(back.has_value()) << to_string(back.error());
  EXPECT_EQ(back->version, 1);
  EXPECT_EQ(back->seq, 42);
  EXPECT_EQ(back->as<msg::Heartbeat>(), hb);
  EXPECT_FALSE(encode_frame_v1(FrameHeader{}, msg::SkytrackTrackSelection::ID, {}).has_value());
}

TEST(MavlinkOne, ExtensionsAreNotSent) {
  msg::CommandAck ack;
  ack.command = std::to_underlying(MavCmd::REQUEST_MESSAGE);
  ack.result = std::to_underlying(MavResult::ACCEPTED);
  ack.progress = 50;
  const auto f = encode_frame_v1(FrameHeader{1, 100, 0}, msg::CommandAck::ID, ack.serialize());
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->bytes[1], msg::CommandAck::MIN_LEN);
  const auto back = decode_frame(f->span());
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->as<msg::CommandAck>()->progress, 0);
}

TEST(Encode, VariantEncodesLikeTheTypedMessage) {
  msg::SkytrackSelectionResult r;
  r.request_id = 3;
  r.frame_id = 1000;
  r.result = static_cast<std::uint8_t>(SkytrackSelectionStatus::UNKNOWN_FRAME);
  const Message m{r};
  EXPECT_EQ(bytes_of(encode(m, FrameHeader{1, 100, 5})), bytes_of(encode(r, FrameHeader{1, 100, 5})));
}

TEST(Encoder, NumbersFramesPerSender) {
  Encoder enc{1, 100};
  for (int i = 0; i < 300; ++i) {
    const auto f = enc.encode(gimbal_heartbeat());
    ASSERT_EQ(f.bytes[4], static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(enc.next_seq(), static_cast<std::uint8_t>(300));
}

TEST(Frame, StripSignatureOfUnsignedIsIdentity) {
  const auto bytes = bytes_of(encode(gimbal_heartbeat(), FrameHeader{1, 154, 0}));
  const auto f = decode_frame(bytes);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(bytes_of(strip_signature(*f)), bytes);
}

}  // namespace
}  // namespace skytrack::protocol
