// CANopen / CiA 402 framing: SDO expedited download/upload/abort, NMT, heartbeat, EMCY, TPDO,
// statusword decoding and the controlword sequence.
#include <gtest/gtest.h>

#include <array>
#include <iostream>
#include <random>
#include <vector>

#include <skytrack/gimbal/can_bus.hpp>
#include <skytrack/gimbal/canopen_protocol.hpp>

namespace skytrack::gimbal::canopen {
namespace {

std::vector<std::uint8_t> bytes(const can_frame& f) { return {f.data, f.data + f.len}; }

TEST(CanopenSdo, ExpeditedDownloadFraming) {
  // Target position 0x607A:00 = −2 (0xFFFFFFFE) to node 5: 0x605, 23 7A 60 00 FE FF FF FF.
  const can_frame f = make_sdo_download(5, {kTargetPosition, 0}, static_cast<std::uint32_t>(-2), 4);
  EXPECT_EQ(f.can_id, 0x605u);
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x23, 0x7A, 0x60, 0x00, 0xFE, 0xFF, 0xFF, 0xFF}));
  // Controlword (2 bytes) 0x000F: 2B 40 60 00 0F 00 00 00.
  EXPECT_EQ(bytes(make_sdo_download(1, {kControlword, 0}, 0x000F, 2)),
            (std::vector<std::uint8_t>{0x2B, 0x40, 0x60, 0x00, 0x0F, 0x00, 0x00, 0x00}));
  // Modes of operation (1 byte) = 1: 2F 60 60 00 01 00 00 00.
  EXPECT_EQ(bytes(make_sdo_download(1, {kModesOfOperation, 0}, 1, 1)),
            (std::vector<std::uint8_t>{0x2F, 0x60, 0x60, 0x00, 0x01, 0x00, 0x00, 0x00}));
  EXPECT_EQ(make_sdo_download(1, {0x2000, 1}, 0x123456, 3).data[0], 0x27);
}

TEST(CanopenSdo, UploadRequestAndReplies) {
  const can_frame req = make_sdo_upload(3, {kPositionActual, 0});
  EXPECT_EQ(req.can_id, 0x603u);
  EXPECT_EQ(bytes(req), (std::vector<std::uint8_t>{0x40, 0x64, 0x60, 0x00, 0, 0, 0, 0}));

  can_frame up = make_frame(0x583, {0x43, 0x64, 0x60, 0x00, 0x10, 0x27, 0x00, 0x00});
  auto r = parse_sdo_reply(up);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoReplyKind::upload_data);
  EXPECT_EQ(r->address, (SdoAddress{kPositionActual, 0}));
  EXPECT_EQ(r->value, 10000u);
  EXPECT_EQ(r->size_bytes, 4);

  up = make_frame(0x583, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x06, 0xAA, 0xBB});  // 2 bytes: garbage above is masked
  r = parse_sdo_reply(up);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->value, 0x0637u);
  EXPECT_EQ(r->size_bytes, 2);

  r = parse_sdo_reply(make_frame(0x583, {0x60, 0x7A, 0x60, 0x00, 0, 0, 0, 0}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoReplyKind::download_ack);

  r = parse_sdo_reply(make_frame(0x583, {0x80, 0x7A, 0x60, 0x00, 0x30, 0x00, 0x09, 0x06}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoReplyKind::abort);
  EXPECT_EQ(r->value, 0x06090030u);
  EXPECT_EQ(describe_abort(r->value), "0x06090030 (value range exceeded)");
}

TEST(CanopenSdo, MalformedRepliesAreTypedErrors) {
  EXPECT_EQ(parse_sdo_reply(make_frame(0x583, {0x43, 0x64, 0x60})).error(), SdoError::wrong_length);
  EXPECT_EQ(parse_sdo_reply(make_frame(0x603, {0x43, 0, 0, 0, 0, 0, 0, 0})).error(), SdoError::not_sdo);
  EXPECT_EQ(parse_sdo_reply(make_frame(0x583, {0x41, 0x64, 0x60, 0, 8, 0, 0, 0})).error(), SdoError::unsupported_command);
  can_frame rtr = make_frame(0x583, {0x43, 0, 0, 0, 0, 0, 0, 0});
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(parse_sdo_reply(rtr).error(), SdoError::not_sdo);
}

TEST(CanopenSdo, ServerSideRoundTrip) {
  const auto req = parse_sdo_request(make_sdo_download(7, {kProfileVelocity, 0}, 20000, 4));
  ASSERT_TRUE(req);
  EXPECT_EQ(req->kind, SdoRequestKind::download);
  EXPECT_EQ(req->value, 20000u);
  EXPECT_EQ(req->size_bytes, 4);
  const auto up = parse_sdo_request(make_sdo_upload(7, {kStatusword, 0}));
  ASSERT_TRUE(up);
  EXPECT_EQ(up->kind, SdoRequestKind::upload);
  const auto reply = parse_sdo_reply(make_sdo_upload_reply(7, {kStatusword, 0}, 0x1237, 2));
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->value, 0x1237u);
  EXPECT_EQ(make_sdo_abort(7, {kStatusword, 0}, 0x06010002).data[0], 0x80);
}

TEST(CanopenNmt, StartHeartbeatEmcy) {
  const can_frame start = make_nmt(NmtCommand::start, 4);
  EXPECT_EQ(start.can_id, 0x000u);
  EXPECT_EQ(bytes(start), (std::vector<std::uint8_t>{0x01, 0x04}));
  ASSERT_TRUE(parse_nmt(start));
  EXPECT_EQ(parse_nmt(start)->node, 4);

  const can_frame hb = make_heartbeat(4, NmtState::operational);
  EXPECT_EQ(hb.can_id, 0x704u);
  EXPECT_EQ(bytes(hb), (std::vector<std::uint8_t>{0x05}));
  EXPECT_EQ(parse_heartbeat(make_frame(0x704, {0x7F})), NmtState::pre_operational);
  EXPECT_EQ(parse_heartbeat(make_frame(0x704, {0x00})), NmtState::boot_up);
  EXPECT_FALSE(parse_heartbeat(make_frame(0x704, {0x33})));

  const can_frame em = make_emcy(4, 0x8611, 0x81);
  EXPECT_EQ(em.can_id, 0x084u);
  EXPECT_EQ(bytes(em), (std::vector<std::uint8_t>{0x11, 0x86, 0x81, 0, 0, 0, 0, 0}));
  const auto e = parse_emcy(em);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->node, 4);
  EXPECT_EQ(e->error_code, 0x8611);
  EXPECT_EQ(describe_emcy(0x8611), "0x8611 (following error)");
  EXPECT_FALSE(parse_emcy(make_frame(0x080, {})));  // SYNC, not EMCY
}

TEST(CanopenPdo, StatuswordAndPosition) {
  EXPECT_EQ(tpdo_cob(1, 3), 0x183u);
  EXPECT_EQ(tpdo_cob(2, 3), 0x283u);
  const can_frame f = make_status_position_pdo(0x283, {0x1637, -5});
  EXPECT_EQ(bytes(f), (std::vector<std::uint8_t>{0x37, 0x16, 0xFB, 0xFF, 0xFF, 0xFF}));
  const auto p = parse_status_position_pdo(f);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->statusword, 0x1637);
  EXPECT_EQ(p->position_counts, -5);
}

TEST(Cia402, StatuswordDecoding) {
  EXPECT_EQ(decode_state(0x0000), DriveState::not_ready);
  EXPECT_EQ(decode_state(0x0250), DriveState::switch_on_disabled);
  EXPECT_EQ(decode_state(0x0231), DriveState::ready_to_switch_on);
  EXPECT_EQ(decode_state(0x0233), DriveState::switched_on);
  EXPECT_EQ(decode_state(0x1637), DriveState::operation_enabled);
  EXPECT_EQ(decode_state(0x0217), DriveState::quick_stop_active);
  EXPECT_EQ(decode_state(0x021F), DriveState::fault_reaction_active);
  EXPECT_EQ(decode_state(0x0218), DriveState::fault);
  for (const DriveState s : {DriveState::not_ready, DriveState::switch_on_disabled, DriveState::ready_to_switch_on,
                             DriveState::switched_on, DriveState::operation_enabled, DriveState::quick_stop_active,
                             DriveState::fault_reaction_active, DriveState::fault})
    EXPECT_EQ(decode_state(encode_state(s)), s) << to_string(s);
}

TEST(Cia402, ControlwordSequenceToOperationEnabled) {
  EXPECT_EQ(next_controlword(DriveState::switch_on_disabled), 0x0006);
  EXPECT_EQ(next_controlword(DriveState::ready_to_switch_on), 0x0007);
  EXPECT_EQ(next_controlword(DriveState::switched_on), 0x000F);
  EXPECT_EQ(next_controlword(DriveState::fault), 0x0080);
  EXPECT_FALSE(next_controlword(DriveState::operation_enabled));
  EXPECT_FALSE(next_controlword(DriveState::fault_reaction_active));
}

TEST(InProcessCan, DeliversToEveryOtherEndpointInOrder) {
  InProcessCanNetwork net;
  auto a = net.open_endpoint();
  auto b = net.open_endpoint();
  auto c = net.open_endpoint();
  ASSERT_TRUE(a->send(make_frame(0x123, {1})));
  ASSERT_TRUE(a->send(make_frame(0x124, {2})));
  for (auto* ep : {b.get(), c.get()}) {
    auto f1 = ep->receive();
    ASSERT_TRUE(f1 && *f1);
    EXPECT_EQ((*f1)->can_id, 0x123u);
    auto f2 = ep->receive();
    ASSERT_TRUE(f2 && *f2);
    EXPECT_EQ((*f2)->data[0], 2);
    auto none = ep->receive();
    ASSERT_TRUE(none);
    EXPECT_FALSE(*none);
  }
  auto own = a->receive();
  ASSERT_TRUE(own);
  EXPECT_FALSE(*own);  // a sender does not hear itself, as with CAN_RAW's default
}

TEST(CanopenCodecs, RandomFramesGiveValuesOrTypedErrors) {
  const std::uint32_t seed = 31337;
  std::cout << "seed=" << seed << "\n";
  std::mt19937 rng{seed};
  int sdo_ok = 0;
  for (int i = 0; i < 20000; ++i) {
    can_frame f{};
    f.can_id = rng() & (CAN_SFF_MASK | CAN_RTR_FLAG);
    f.len = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    if (auto r = parse_sdo_reply(f)) {
      ++sdo_ok;
      EXPECT_LE(r->size_bytes, 4);
      if (r->kind == SdoReplyKind::upload_data && r->size_bytes < 4) {
        EXPECT_LT(r->value, 1u << (8 * r->size_bytes));
      }
    }
    (void)parse_sdo_request(f);
    if (const auto h = parse_heartbeat(f)) {
      EXPECT_EQ(f.len, 1);
    }
    if (const auto e = parse_emcy(f)) {
      EXPECT_GT(e->node, 0);
    }
    (void)parse_nmt(f);
    (void)parse_status_position_pdo(f);
    (void)decode_state(static_cast<std::uint16_t>(rng()));
  }
  EXPECT_GT(sdo_ok, 0);
}

}  // namespace
}  // namespace skytrack::gimbal::canopen
