#include <gtest/gtest.h>

#include <cmath>

#include <skytrack/payload/param_table.hpp>

namespace skytrack::payload {
namespace {
using protocol::MavParamType;

ParamTable make_table(std::vector<std::pair<std::string, double>>* applied = nullptr) {
  ParamTable t;
  const auto record = [applied](const std::string& n, double v) {
    if (applied) applied->emplace_back(n, v);
    return true;
  };
  EXPECT_FALSE(t.add({"TRK_THRESH", MavParamType::REAL32, 0.5, 1.0, 0.9, "ZNCC threshold"}, record));
  EXPECT_FALSE(t.add({"TRK_ANGLES", MavParamType::INT32, 1, 72, 36, "rotated templates"}, record));
  EXPECT_FALSE(t.add({"GMB_DEADBAND", MavParamType::REAL32, 0, 50, 2, "px"},
                     [](const std::string&, double v) { return v != 13.0; }));  // a component's own rule
  return t;
}

TEST(ParamTable, ListsByIndexWithCount) {
  const auto t = make_table();
  ASSERT_EQ(t.count(), 3);
  const auto p1 = t.by_index(1);
  ASSERT_TRUE(p1);
  EXPECT_EQ(p1->name, "TRK_ANGLES");
  EXPECT_EQ(p1->type, MavParamType::INT32);
  EXPECT_FLOAT_EQ(p1->value, 36.0F);
  EXPECT_EQ(p1->index, 1);
  EXPECT_EQ(p1->count, 3);
  EXPECT_FALSE(t.by_index(3));
}

TEST(ParamTable, ReadsByWireNameNulPaddedOrExactly16) {
  ParamTable t = make_table();
  ASSERT_FALSE(t.add({"ABCDEFGHIJKLMNOP", MavParamType::UINT8, 0, 1, 0, "16 chars"}));
  const char padded[16] = {'T', 'R', 'K', '_', 'T', 'H', 'R', 'E', 'S', 'H', 0, 0, 0, 0, 0, 0};
  ASSERT_TRUE(t.by_name(std::string_view{padded, 16}));
  EXPECT_FLOAT_EQ(t.by_name(std::string_view{padded, 16})->value, 0.9F);
  EXPECT_TRUE(t.by_name("ABCDEFGHIJKLMNOP"));
  EXPECT_FALSE(t.by_name("NOPE"));
}

TEST(ParamTable, SetInRangeAppliesAndReturnsTheNewValue) {
  std::vector<std::pair<std::string, double>> applied;
  ParamTable t = make_table(&applied);
  const auto r = t.set("TRK_THRESH", 0.8F);
  EXPECT_EQ(r.status, ParamSetStatus::ok);
  ASSERT_TRUE(r.current);
  EXPECT_FLOAT_EQ(r.current->value, 0.8F);
  ASSERT_EQ(applied.size(), 1U);
  EXPECT_EQ(applied[0].first, "TRK_THRESH");
  EXPECT_NEAR(*t.value("TRK_THRESH"), 0.8, 1e-6);
}

TEST(ParamTable, RefusedSetsKeepAndReturnTheOldValue) {
  std::vector<std::pair<std::string, double>> applied;
  ParamTable t = make_table(&applied);
  auto r = t.set("TRK_THRESH", 1.5F);
  EXPECT_EQ(r.status, ParamSetStatus::out_of_range);
  EXPECT_FLOAT_EQ(r.current->value, 0.9F);
  r = t.set("TRK_THRESH", std::nanf(""));
  EXPECT_EQ(r.status, ParamSetStatus::out_of_range);
  r = t.set("TRK_ANGLES", 12.5F);
  EXPECT_EQ(r.status, ParamSetStatus::not_integer);
  EXPECT_FLOAT_EQ(r.current->value, 36.0F);
  r = t.set("GMB_DEADBAND", 13.0F);
  EXPECT_EQ(r.status, ParamSetStatus::refused);
  EXPECT_FLOAT_EQ(r.current->value, 2.0F);
  r = t.set("NOPE", 1.0F);
  EXPECT_EQ(r.status, ParamSetStatus::unknown_name);
  EXPECT_FALSE(r.current);
  EXPECT_TRUE(applied.empty());
}

TEST(ParamTable, AddRejectsBadSpecs) {
  ParamTable t;
  EXPECT_EQ(t.add({"ABCDEFGHIJKLMNOPQ", MavParamType::REAL32, 0, 1, 0, ""}), ParamAddError::name_too_long);
  EXPECT_EQ(t.add({"", MavParamType::REAL32, 0, 1, 0, ""}), ParamAddError::name_empty);
  EXPECT_EQ(t.add({"X", MavParamType::REAL32, 0, 1, 2, ""}), ParamAddError::bad_range);
  EXPECT_FALSE(t.add({"X", MavParamType::REAL32, 0, 1, 1, ""}));
  EXPECT_EQ(t.add({"X", MavParamType::REAL32, 0, 1, 1, ""}), ParamAddError::duplicate);
}

}  // namespace
}  // namespace skytrack::payload
