// Leave-one-sequence-out cross-validation on hand-made results: each sequence is scored by the grid
// point chosen on the others, and the fit-on-all point is the best over all of them.
#include <gtest/gtest.h>

#include "skytrack/eval/cross_validate.hpp"

namespace ev = skytrack::eval;

namespace {

ev::ResultRow row(const std::string& tracker, const std::string& sequence, double p20, double auc) {
  ev::ResultRow r;
  r.tracker = tracker;
  r.sequence = sequence;
  r.precision20 = p20;
  r.success_auc = auc;
  return r;
}

}  // namespace

TEST(CrossValidation, GridAxesAndTheirProduct) {
  const auto a = ev::parse_grid_axis("cf_padding=1,1.5,2");
  ASSERT_TRUE(a) << a.error();
  EXPECT_EQ(a->field, "cf_padding");
  EXPECT_EQ(a->values, (std::vector<std::string>{"1", "1.5", "2"}));
  const auto b = ev::parse_grid_axis("kalman_sigma=0.4,4");
  ASSERT_TRUE(b);
  EXPECT_EQ(ev::grid_trackers("skytrack", {*a, *b}),
            (std::vector<std::string>{"skytrack:cf_padding=1:kalman_sigma=0.4", "skytrack:cf_padding=1:kalman_sigma=4",
                                      "skytrack:cf_padding=1.5:kalman_sigma=0.4", "skytrack:cf_padding=1.5:kalman_sigma=4",
                                      "skytrack:cf_padding=2:kalman_sigma=0.4", "skytrack:cf_padding=2:kalman_sigma=4"}));
  EXPECT_EQ(ev::grid_trackers("paper", {}), std::vector<std::string>{"paper"});
  for (const char* bad : {"cf_padding", "=1,2", "cf_padding=", "cf_padding=1,,2", "cf_padding=1,1", "a=1:b=2"}) {
    EXPECT_FALSE(ev::parse_grid_axis(bad)) << bad;
  }
}

// (P20 + AUC) / 2 per sequence: A 0.80, 0.70, 0.15; B 0.45, 0.45, 0.85. Held out S1 (chosen on S2 + S3:
// A 0.85 < B 1.30) and S2 (S1 + S3: A 0.95 < B 1.30) get B; S3 (S1 + S2: A 1.50 > B 0.90) gets A, not its
// own best B. Fit on all: B (1.75 > 1.65). Rows of other trackers and mean rows are ignored.
TEST(CrossValidation, EachSequenceIsScoredByThePointChosenWithoutIt) {
  const std::vector<std::string> points{"A", "B"};
  const std::vector<ev::ResultRow> rows{
      row("A", "S1", 0.9, 0.7), row("A", "S2", 0.8, 0.6), row("A", "S3", 0.2, 0.1), row("A", "mean", 0, 0),
      row("B", "S1", 0.5, 0.4), row("B", "S2", 0.5, 0.4), row("B", "S3", 0.9, 0.8), row("other", "S1", 1, 1)};
  const auto cv = ev::cross_validate(rows, points);
  ASSERT_TRUE(cv) << cv.error();
  ASSERT_EQ(cv->held_out.size(), 3u);
  EXPECT_EQ(cv->held_out[0].sequence, "S1");
  EXPECT_EQ(cv->held_out[0].chosen, "B");
  EXPECT_EQ(cv->held_out[1].chosen, "B");
  EXPECT_EQ(cv->held_out[2].chosen, "A");
  EXPECT_NEAR(cv->held_out[2].precision20, 0.2, 1e-12);
  EXPECT_NEAR(cv->precision20, (0.5 + 0.5 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(cv->success_auc, (0.4 + 0.4 + 0.1) / 3, 1e-12);
  EXPECT_EQ(cv->fit_all, "B");
  EXPECT_NEAR(cv->fit_precision20, (0.5 + 0.5 + 0.9) / 3, 1e-12);
  EXPECT_NEAR(cv->fit_success_auc, (0.4 + 0.4 + 0.8) / 3, 1e-12);
  const std::string table = ev::cross_validation_table(*cv);
  EXPECT_NE(table.find("cross-validated mean: precision20 0.4000, success AUC 0.3000"), std::string::npos) << table;
  EXPECT_NE(table.find("fit on all (B): precision20 0.6333, success AUC 0.5333"), std::string::npos) << table;
  EXPECT_EQ(ev::cross_validation_csv(*cv),
            "sequence,chosen,precision20,success_auc\nS1,B,0.5000,0.4000\nS2,B,0.5000,0.4000\nS3,A,0.2000,0.1000\n"
            "cross-validated mean,,0.4000,0.3000\nfit-on-all,B,0.6333,0.5333\n");
}

TEST(CrossValidation, TiesGoToTheEarlierPointAndMissingResultsAreErrors) {
  const std::vector<ev::ResultRow> tie{row("A", "S1", 0.5, 0.5), row("A", "S2", 0.5, 0.5), row("B", "S1", 0.5, 0.5),
                                       row("B", "S2", 0.5, 0.5)};
  const auto cv = ev::cross_validate(tie, {"A", "B"});
  ASSERT_TRUE(cv);
  EXPECT_EQ(cv->fit_all, "A");
  const auto missing = ev::cross_validate({row("A", "S1", 1, 1), row("A", "S2", 1, 1), row("B", "S1", 1, 1)}, {"A", "B"});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error(), "no result for B on S2");
  EXPECT_FALSE(ev::cross_validate({row("A", "S1", 1, 1)}, {"A"}));  // one sequence: nothing to hold out
}
