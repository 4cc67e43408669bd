#include <gtest/gtest.h>

#include <string_view>

#include "skytrack/transfer/crc32.hpp"

namespace {
std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

TEST(Crc32, MatchesTheIsoHdlcCheckValue) { EXPECT_EQ(skytrack::transfer::crc32(bytes("123456789")), 0xCBF43926U); }

TEST(Crc32, ContinuesARunningValue) {
  using skytrack::transfer::crc32;
  EXPECT_EQ(crc32(bytes("6789"), crc32(bytes("12345"))), crc32(bytes("123456789")));
  EXPECT_EQ(crc32({}), 0U);
}
