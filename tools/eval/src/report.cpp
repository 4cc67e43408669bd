#include "skytrack/eval/report.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

namespace skytrack::eval {

std::vector<ResultRow> summarise(const std::vector<SequenceRun>& runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<ResultRow>> by_tracker;
  for (const auto& sequence : runs) {
    for (const auto& run : sequence.runs) {
      if (!by_tracker.contains(run.tracker)) order.push_back(run.tracker);
      const Score s = score(run.frames);
      const Timing t = timing(run.update_ms);
      by_tracker[run.tracker].push_back(ResultRow{run.tracker, sequence.sequence, s.scored_frames, s.precision20,
                                                  s.success_auc, s.lost_fraction, s.reacquisitions, t.median_ms,
                                                  t.mean_ms});
    }
  }
  std::vector<ResultRow> rows;
  for (const auto& tracker : order) {
    const auto& group = by_tracker[tracker];
    ResultRow mean{tracker, std::string{kMeanSequence}};
    for (const auto& row : group) {
      rows.push_back(row);
      mean.frames += row.frames;
      mean.precision20 += row.precision20;
      mean.success_auc += row.success_auc;
      mean.lost_fraction += row.lost_fraction;
      mean.reacquisitions += row.reacquisitions;
      mean.ms_median += row.ms_median;
      mean.ms_mean += row.ms_mean;
    }
    const double n = static_cast<double>(group.size());
    mean.precision20 /= n;
    mean.success_auc /= n;
    mean.lost_fraction /= n;
    mean.ms_median /= n;
    mean.ms_mean /= n;
    rows.push_back(mean);
  }
  return rows;
}

namespace {
const std::vector<std::string> kColumns{"tracker",     "sequence",      "frames",         "precision20", "success_auc",
                                        "lost_fraction", "reacquisitions", "ms_median", "ms_mean"};

std::vector<std::string> cells(const ResultRow& r) {
  return {r.tracker,
          r.sequence,
          std::to_string(r.frames),
          fmt::format("{:.4f}", r.precision20),
          fmt::format("{:.4f}", r.success_auc),
          fmt::format("{:.4f}", r.lost_fraction),
          std::to_string(r.reacquisitions),
          fmt::format("{:.3f}", r.ms_median),
          fmt::format("{:.3f}", r.ms_mean)};
}
}  // namespace

std::string to_csv(const std::vector<ResultRow>& rows) {
  std::string out;
  for (std::size_t i = 0; i < kColumns.size(); ++i) out += (i ? "," : "") + kColumns[i];
  out += '\n';
  for (const auto& row : rows) {
    const auto c = cells(row);
    for (std::size_t i = 0; i < c.size(); ++i) out += (i ? "," : "") + c[i];
    out += '\n';
  }
  return out;
}

std::string to_table(const std::vector<ResultRow>& rows) {
  std::vector<std::size_t> width(kColumns.size());
  for (std::size_t i = 0; i < kColumns.size(); ++i) width[i] = kColumns[i].size();
  std::vector<std::vector<std::string>> body;
  for (const auto& row : rows) {
    body.push_back(cells(row));
    for (std::size_t i = 0; i < width.size(); ++i) width[i] = std::max(width[i], body.back()[i].size());
  }
  // Names left-aligned, numbers right-aligned; a rule under the header and after each mean row.
  const auto line = [&](const std::vector<std::string>& c) {
    std::string out;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (i) out += "  ";
      out += i < 2 ? fmt::format("{:<{}}", c[i], width[i]) : fmt::format("{:>{}}", c[i], width[i]);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + '\n';
  };
  std::size_t total = 0;
  for (auto w : width) total += w;
  const std::string rule(total + 2 * (width.size() - 1), '-');
  std::string out = line(kColumns) + rule + '\n';
  for (std::size_t r = 0; r < rows.size(); ++r) {
    out += line(body[r]);
    if (rows[r].sequence == kMeanSequence) out += rule + '\n';
  }
  return out;
}

std::string boxes_text(const TrackerRun& run) {
  std::string out;
  for (const auto& f : run.frames) {
    if (f.reported) {
      out += fmt::format("{:.2f},{:.2f},{:.2f},{:.2f}\n", f.box.x, f.box.y, f.box.width, f.box.height);
    } else {
      out += "0,0,0,0\n";
    }
  }
  return out;
}

expected<void, std::string> write_text(const std::filesystem::path& file, const std::string& text) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  if (ec) return skytrack::unexpected(file.parent_path().string() + ": " + ec.message());
  std::ofstream out{file, std::ios::binary | std::ios::trunc};
  out << text;
  out.close();
  if (!out) return skytrack::unexpected(file.string() + ": cannot be written");
  return {};
}

expected<void, std::string> write_boxes(const std::filesystem::path& dir, const SequenceRun& run) {
  for (const auto& tracker : run.runs) {
    if (auto ok = write_text(dir / tracker.tracker / (run.sequence + ".txt"), boxes_text(tracker)); !ok) return ok;
  }
  return {};
}

}  // namespace skytrack::eval
