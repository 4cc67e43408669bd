#pragma once
// What skytrack-eval writes: results.csv, the same as an aligned table, and per-frame boxes.
//   results.csv: header
//   "tracker,sequence,frames,precision20,success_auc,lost_fraction,reacquisitions,ms_median,ms_mean",
//   one row per tracker and sequence, then per tracker a row with sequence "mean": frames and
//   re-acquisitions summed, every other column the unweighted mean over that tracker's sequences (each
//   sequence weighs the same, as in the OTB toolkit's overall plots). frames = scored frames; precision20
//   in original-resolution pixels; ms_* = update() time per frame.
#include <filesystem>
#include <string>
#include <vector>

#include "skytrack/eval/metrics.hpp"
#include "skytrack/eval/runner.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

inline constexpr std::string_view kMeanSequence = "mean";

struct ResultRow {
  std::string tracker;
  std::string sequence;
  std::size_t frames = 0;
  double precision20 = 0.0;
  double success_auc = 0.0;
  double lost_fraction = 0.0;
  std::size_t reacquisitions = 0;
  double ms_median = 0.0;
  double ms_mean = 0.0;
};

// Rows grouped by tracker (in the order trackers first appear), each group ending with its mean row.
[[nodiscard]] std::vector<ResultRow> summarise(const std::vector<SequenceRun>& runs);

[[nodiscard]] std::string to_csv(const std::vector<ResultRow>& rows);
[[nodiscard]] std::string to_table(const std::vector<ResultRow>& rows);

// "x,y,w,h" per frame of the sequence, original pixels, "0,0,0,0" where the tracker gave nothing.
[[nodiscard]] std::string boxes_text(const TrackerRun& run);
// Writes dir/<tracker>/<sequence>.txt for every run; the error names the file that failed.
[[nodiscard]] expected<void, std::string> write_boxes(const std::filesystem::path& dir, const SequenceRun& run);
[[nodiscard]] expected<void, std::string> write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace skytrack::eval
