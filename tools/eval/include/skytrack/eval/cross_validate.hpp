#pragma once
// Leave-one-sequence-out cross-validation of a few tracker parameters (skytrack-eval --cross-validate).
// A grid of Params values (each axis "field=v1,v2,..." for one field, the grid their product) becomes one
// tracker per point, "skytrack:field=v1:other=w1"; all run in lock-step on every sequence. Then each
// sequence is scored with the point chosen on the OTHER sequences — the one with the best mean of
// (precision20 + success AUC) / 2 over them, ties to the earlier point — so no sequence helps choose its
// own parameters. The fit-on-all point (best over every sequence) is reported beside it: the gap between
// the two says how much the choice overfits.
#include <string>
#include <string_view>
#include <vector>

#include "skytrack/eval/report.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

struct GridAxis {
  std::string field;
  std::vector<std::string> values;  // as written (they become part of the tracker names)
};

// "field=v1,v2,..." (one axis); the error says what is wrong with it.
[[nodiscard]] expected<GridAxis, std::string> parse_grid_axis(std::string_view text);
// The grid's points as tracker names, base first: "base:f1=a:f2=x", "base:f1=a:f2=y", ... (the last axis
// varies fastest). No axes: just the base.
[[nodiscard]] std::vector<std::string> grid_trackers(std::string_view base, const std::vector<GridAxis>& axes);

struct HeldOut {
  std::string sequence;
  std::string chosen;  // the grid point chosen without this sequence
  double precision20 = 0.0;
  double success_auc = 0.0;
};

struct CrossValidation {
  std::vector<HeldOut> held_out;  // one per sequence, in the order of the rows
  double precision20 = 0.0;       // means over held_out (each sequence scored by parameters chosen without it)
  double success_auc = 0.0;
  std::string fit_all;            // the point best over all sequences
  double fit_precision20 = 0.0;   // and its means over all of them
  double fit_success_auc = 0.0;
};

// rows: summarise()'s rows (mean rows are ignored); points: the grid's tracker names. Needs at least two
// sequences and every point on every sequence; the error says which is missing.
[[nodiscard]] expected<CrossValidation, std::string> cross_validate(const std::vector<ResultRow>& rows,
                                                                    const std::vector<std::string>& points);

// The per-sequence table and the two summary lines, and the same as CSV
// ("sequence,chosen,precision20,success_auc", then "cross-validated mean" and "fit-on-all <point>" rows).
[[nodiscard]] std::string cross_validation_table(const CrossValidation& cv);
[[nodiscard]] std::string cross_validation_csv(const CrossValidation& cv);

}  // namespace skytrack::eval
