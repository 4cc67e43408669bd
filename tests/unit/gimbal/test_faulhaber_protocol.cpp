// FAULHABER RS232 ASCII: encoder and parsers on byte strings.
#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <skytrack/gimbal/faulhaber_protocol.hpp>

namespace skytrack::gimbal::faulhaber {
namespace {

std::vector<ReplyParser::Item> parse(ReplyParser& p, const std::string& bytes) {
  std::vector<ReplyParser::Item> out;
  p.feed(std::span<const std::uint8_t>{reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, out);
  return out;
}

TEST(FaulhaberEncode, NodeCommandArgumentCr) {
  EXPECT_EQ(encode(2, Command::load_absolute, -1500), "2LA-1500\r");
  EXPECT_EQ(encode(1, Command::move), "1M\r");
  EXPECT_EQ(encode(12, Command::position), "12POS\r");
  EXPECT_EQ(encode(kBroadcast, Command::enable), "EN\r");
  EXPECT_EQ(encode(3, Command::answer_mode, 2), "3ANSW2\r");
  EXPECT_EQ(encode(1, Command::load_relative, 2147483647), "1LR2147483647\r");
  EXPECT_EQ(encode(1, Command::status), "1GST\r");
  EXPECT_EQ(encode(1, Command::fault_status), "1GFS\r");
}

TEST(FaulhaberReplies, SplitsAndClassifiesLines) {
  ReplyParser p;
  const auto items = parse(p, "OK\r\n-98956\r\n0001100\r\nUnknown command\r\np\r\n");
  ASSERT_EQ(items.size(), 5u);
  EXPECT_EQ(items[0]->kind, ReplyKind::ok);
  EXPECT_EQ(items[1]->kind, ReplyKind::data);
  EXPECT_EQ(items[1]->text, "-98956");
  EXPECT_EQ(items[2]->text, "0001100");
  EXPECT_EQ(items[3]->kind, ReplyKind::error);
  EXPECT_EQ(items[4]->kind, ReplyKind::async);
}

TEST(FaulhaberReplies, LineSplitAcrossFeeds) {
  ReplyParser p;
  EXPECT_TRUE(parse(p, "12").empty());
  EXPECT_TRUE(parse(p, "34").empty());
  const auto items = parse(p, "5\r\nO");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(parse_integer(items[0]->text), 12345);
  const auto more = parse(p, "K\r\n");
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(more[0]->kind, ReplyKind::ok);
}

TEST(FaulhaberReplies, GarbageIsAnErrorAndTheParserResynchronises) {
  ReplyParser p;
  const std::string noise = "\x01\xff\x80zz\r\n42\r\n";
  const auto items = parse(p, noise);
  ASSERT_EQ(items.size(), 2u);
  ASSERT_FALSE(items[0]);
  EXPECT_EQ(items[0].error(), ParseError::bad_byte);
  ASSERT_TRUE(items[1]);
  EXPECT_EQ(items[1]->text, "42");
}

TEST(FaulhaberReplies, OverlongLineIsRefused) {
  ReplyParser p;
  const auto items = parse(p, std::string(200, '7') + "\r\nOK\r\n");
  ASSERT_EQ(items.size(), 2u);
  ASSERT_FALSE(items[0]);
  EXPECT_EQ(items[0].error(), ParseError::line_too_long);
  EXPECT_EQ(items[1]->kind, ReplyKind::ok);
}

TEST(FaulhaberReplies, FlowControlBytesAreSkipped) {
  ReplyParser p;
  const auto items = parse(p, "1\x13" "2\x11\r\n");
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0]->text, "12");
}

TEST(FaulhaberReplies, IntegerParsing) {
  EXPECT_EQ(parse_integer("0"), 0);
  EXPECT_EQ(parse_integer("-2147483648"), -2147483647 - 1);
  EXPECT_EQ(parse_integer("+17"), 17);
  EXPECT_FALSE(parse_integer("2147483648"));
  EXPECT_FALSE(parse_integer("12a"));
  EXPECT_FALSE(parse_integer(""));
  EXPECT_FALSE(parse_integer("OK"));
}

TEST(FaulhaberReplies, StatusStrings) {
  const auto s = parse_status("1001100");
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->position_mode);
  EXPECT_TRUE(s->enabled);
  EXPECT_TRUE(s->target_reached);
  EXPECT_FALSE(parse_status("100110"));
  EXPECT_FALSE(parse_status("1002100"));
  const auto f = parse_fault_status("1001");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->overtemperature);
  EXPECT_FALSE(f->current_limiting);
  EXPECT_TRUE(f->overvoltage);
  EXPECT_EQ(describe(*f), "overtemperature, overvoltage");
  EXPECT_FALSE(parse_fault_status("10x1"));
}

TEST(FaulhaberRequests, ParsesWhatTheEncoderWrites) {
  const auto r = parse_request("2LA-1500");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->node, 2);
  EXPECT_EQ(r->name, "LA");
  EXPECT_EQ(r->argument, -1500);
  const auto b = parse_request(" pos ");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->node, kBroadcast);
  EXPECT_EQ(b->name, "POS");
  EXPECT_FALSE(b->argument);
  EXPECT_FALSE(parse_request("3"));
  EXPECT_FALSE(parse_request("3LA12x"));
  EXPECT_FALSE(parse_request("300EN"));
  EXPECT_EQ(parse_request("1LA99999999999").error(), RequestError::argument_out_of_range);
}

TEST(FaulhaberReplies, RandomBytesNeverYieldAnUnboundedLine) {
  const std::uint32_t seed = 90210;
  std::cout << "seed=" << seed << "\n";
  std::mt19937 rng{seed};
  ReplyParser p;
  std::size_t lines = 0;
  for (int round = 0; round < 200; ++round) {
    std::vector<std::uint8_t> noise(rng() % 300);
    for (auto& b : noise) b = static_cast<std::uint8_t>(rng());
    std::vector<ReplyParser::Item> out;
    p.feed(noise, out);
    for (const auto& item : out) {
      ++lines;
      if (item) {
        EXPECT_LE(item->text.size(), kMaxLine);
        for (const char c : item->text) EXPECT_TRUE(c >= 0x20 && c <= 0x7E);
      }
    }
    (void)parse_request(std::string(noise.begin(), noise.end()));  // must not crash either
  }
  EXPECT_GT(lines, 0u);
}

}  // namespace
}  // namespace skytrack::gimbal::faulhaber
