// The one config reader: unread keys refused with their line and the keys known there, integers read
// as YAML 1.2 does, validate()'s FieldErrors mapped back to lines, errors in file order, files refused
// by path and reason.
#include <gtest/gtest.h>

#include <fstream>

#include "skytrack/shared/config.hpp"
#include "skytrack/test/config_errors.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::config {
namespace {

struct Inner {
  double rate_hz = 1.0;
  int count = 3;
};
struct Sample {
  std::string name = "x";
  Inner inner;
  std::vector<Inner> items;
  [[nodiscard]] FieldErrors validate() const {
    FieldErrors e;
    if (!(inner.rate_hz > 0)) e.push_back({"inner.rate_hz", "must be > 0"});
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (items[i].count < 0) e.push_back({"items[" + std::to_string(i) + "].count", "must be >= 0"});
    }
    return e;
  }
};

expected<Sample, ConfigErrors> load(const std::string& text) {
  auto reader = Reader::from_string(text, "s.yaml");
  if (!reader) return unexpected(ConfigErrors{reader.error()});
  Sample s;
  Node root = reader->root();
  root.read("name", s.name);
  const Node inner = root.child("inner");
  if (inner.expect_map()) {
    inner.read("rate_hz", s.inner.rate_hz);
    inner.read("count", s.inner.count);
  }
  const Node items = root.child("items");
  if (items.present() && !items.is_sequence()) items.error("must be a list");
  for (std::size_t i = 0; i < items.size(); ++i) {
    Inner it;
    items.at(i).read("count", it.count);
    s.items.push_back(it);
  }
  return reader->finish(s);
}

TEST(ConfigReader, KeysNobodyReadAreRefusedWithTheirLineAndTheKnownKeys) {
  const auto r = load("name: a\ninner:\n  rate_hz: 2\n  rtae_hz: 3\nitems:\n  - {count: 1, cuont: 2}\nbogus: 1\n");
  ASSERT_TRUE(test::refused_naming(r, {"s.yaml:4: inner.rtae_hz: unknown key (known here: count, rate_hz)",
                                       "s.yaml:6: items[0].cuont: unknown key (known here: count)",
                                       "s.yaml:7: bogus: unknown key (known here: inner, items, name)"}));
  EXPECT_EQ(r.error().size(), 3U) << to_string(r.error());
}

TEST(ConfigReader, ASectionOfTheWrongTypeIsOneErrorNotOnePerKey) {
  const auto r = load("inner: [1, 2]\nname: {a: 1, b: 2}\nitems: {count: 1}\n");
  ASSERT_TRUE(test::refused_naming(r, {"s.yaml:1: inner: expected a mapping, got a list",
                                       "s.yaml:2: name: expected a value, got a mapping", "s.yaml:3: items: must be a list"}));
  EXPECT_EQ(r.error().size(), 3U) << to_string(r.error());  // not also "items.count: unknown key"
}

TEST(ConfigReader, IntegersAreDecimalOrHexNeverOctal) {
  auto r = load("inner: {count: 010}\n");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->inner.count, 10);
  r = load("inner: {count: 0x10}\n");
  ASSERT_TRUE(r) << to_string(r.error());
  EXPECT_EQ(r->inner.count, 16);
  r = load("inner: {count: 1.5}\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().front().to_string(), "s.yaml:1: inner.count: expected an integer, got '1.5'");
  r = load("inner: {count: 3000000000}\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().front().to_string(),
            "s.yaml:1: inner.count: value 3000000000 out of range [-2147483648, 2147483647]");
}

TEST(ConfigReader, ValidateErrorsPointAtTheirLinesInFileOrder) {
  const auto r = load("items:\n  - {count: 1}\n  - {count: -1}\ninner:\n  rate_hz: 0\nname: [x]\n");
  ASSERT_FALSE(r);
  ASSERT_EQ(r.error().size(), 3U) << to_string(r.error());
  EXPECT_EQ(r.error()[0].to_string(), "s.yaml:3: items[1].count: must be >= 0");
  EXPECT_EQ(r.error()[1].to_string(), "s.yaml:5: inner.rate_hz: must be > 0");
  EXPECT_EQ(r.error()[2].to_string(), "s.yaml:6: name: expected a value, got a list");
}

TEST(ConfigReader, RequireAndChoiceNameWhatIsMissingOrAllowed) {
  auto reader = Reader::from_string("a:\n  mode: fast\n", "c.yaml");
  ASSERT_TRUE(reader);
  enum class Mode { slow, normal };
  Mode mode = Mode::normal;
  double speed = 0;
  const Node a = reader->root().child("a");
  EXPECT_FALSE(a.read_choice("mode", mode, {{"slow", Mode::slow}, {"normal", Mode::normal}}));
  EXPECT_FALSE(a.require("speed_mps", speed));
  const std::string text = to_string(reader->errors());
  EXPECT_NE(text.find("c.yaml:2: a.mode: must be one of slow, normal, got 'fast'"), std::string::npos) << text;
  EXPECT_NE(text.find("c.yaml:2: a.speed_mps: missing"), std::string::npos) << text;
}

TEST(ConfigReader, FilesAreRefusedByPathAndReason) {
  test::TempDir dir;
  auto r = Reader::from_file(dir.path());
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().to_string(), dir.path().string() + ": is a directory, not a file");
  r = Reader::from_file(dir / "missing.yaml");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().to_string(), (dir / "missing.yaml").string() + ": no such file");
  std::ofstream{dir / "ok.yaml"} << "name: y\n";
  r = Reader::from_file(dir / "ok.yaml");
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->file(), (dir / "ok.yaml").string());
}

}  // namespace
}  // namespace skytrack::config
