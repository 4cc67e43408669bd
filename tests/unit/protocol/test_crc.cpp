#include <gtest/gtest.h>

#include <skytrack/protocol/crc.hpp>

#include <cstdint>
#include <span>
#include <string_view>

namespace skytrack::protocol {
namespace {

std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc16Mcrf4xx, CheckValueOf123456789) { EXPECT_EQ(crc16_mcrf4xx(bytes("123456789")), 0x6F91); }

TEST(Crc16Mcrf4xx, EmptyInputIsTheInitialValue) { EXPECT_EQ(crc16_mcrf4xx({}), 0xFFFF); }

TEST(Crc16Mcrf4xx, AccumulatesAcrossCalls) {
  const auto whole = crc16_mcrf4xx(bytes("123456789"));
  EXPECT_EQ(crc16_mcrf4xx(bytes("6789"), crc16_mcrf4xx(bytes("12345"))), whole);
}

TEST(Crc32IsoHdlc, CheckValueOf123456789) { EXPECT_EQ(crc32(bytes("123456789")), 0xCBF43926U); }

TEST(Crc32IsoHdlc, ContinuesLikeZlib) {
  EXPECT_EQ(crc32(bytes("6789"), crc32(bytes("12345"))), 0xCBF43926U);
  EXPECT_EQ(crc32({}), 0U);
}

}  // namespace
}  // namespace skytrack::protocol
