#include "skytrack/eval/cross_validate.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

namespace skytrack::eval {

expected<GridAxis, std::string> parse_grid_axis(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    return skytrack::unexpected("grid axis '" + std::string{text} + "': want field=v1,v2,...");
  }
  GridAxis axis{std::string{text.substr(0, eq)}, {}};
  std::string_view rest = text.substr(eq + 1);
  while (true) {
    const auto comma = rest.find(',');
    const std::string_view value = rest.substr(0, comma);
    if (value.empty() || value.find_first_of(":= ") != std::string_view::npos) {
      return skytrack::unexpected("grid axis '" + std::string{text} + "': empty or malformed value '" +
                                  std::string{value} + "'");
    }
    if (std::find(axis.values.begin(), axis.values.end(), value) != axis.values.end()) {
      return skytrack::unexpected("grid axis '" + std::string{text} + "': '" + std::string{value} + "' twice");
    }
    axis.values.emplace_back(value);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return axis;
}

std::vector<std::string> grid_trackers(std::string_view base, const std::vector<GridAxis>& axes) {
  std::vector<std::string> names{std::string{base}};
  for (const auto& axis : axes) {
    std::vector<std::string> next;
    for (const auto& name : names) {
      for (const auto& v : axis.values) next.push_back(name + ":" + axis.field + "=" + v);
    }
    names = std::move(next);
  }
  return names;
}

namespace {

struct Figures {
  double precision20 = 0.0;
  double success_auc = 0.0;
};

// The point with the best mean (P20 + AUC) / 2 over `sequences` (ties: the earlier point).
std::size_t best_point(const std::vector<std::string>& points, const std::vector<std::string>& sequences,
                       const std::map<std::string, std::map<std::string, Figures>>& by_point) {
  std::size_t best = 0;
  double best_value = -1.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double sum = 0.0;
    for (const auto& s : sequences) {
      const Figures& f = by_point.at(points[i]).at(s);
      sum += 0.5 * (f.precision20 + f.success_auc);
    }
    if (sum > best_value + 1e-12) {
      best_value = sum;
      best = i;
    }
  }
  return best;
}

}  // namespace

expected<CrossValidation, std::string> cross_validate(const std::vector<ResultRow>& rows,
                                                      const std::vector<std::string>& points) {
  if (points.empty()) return skytrack::unexpected(std::string{"no grid points"});
  std::map<std::string, std::map<std::string, Figures>> by_point;
  std::vector<std::string> sequences;
  for (const auto& r : rows) {
    if (r.sequence == kMeanSequence) continue;
    if (std::find(points.begin(), points.end(), r.tracker) == points.end()) continue;
    by_point[r.tracker][r.sequence] = {r.precision20, r.success_auc};
    if (std::find(sequences.begin(), sequences.end(), r.sequence) == sequences.end()) sequences.push_back(r.sequence);
  }
  if (sequences.size() < 2) return skytrack::unexpected(std::string{"cross-validation needs at least two sequences"});
  for (const auto& p : points) {
    for (const auto& s : sequences) {
      if (!by_point[p].contains(s)) return skytrack::unexpected("no result for " + p + " on " + s);
    }
  }
  CrossValidation cv;
  for (const auto& held : sequences) {
    std::vector<std::string> others;
    for (const auto& s : sequences) {
      if (s != held) others.push_back(s);
    }
    const std::string& chosen = points[best_point(points, others, by_point)];
    const Figures& f = by_point[chosen][held];
    cv.held_out.push_back({held, chosen, f.precision20, f.success_auc});
    cv.precision20 += f.precision20;
    cv.success_auc += f.success_auc;
  }
  const auto n = static_cast<double>(sequences.size());
  cv.precision20 /= n;
  cv.success_auc /= n;
  cv.fit_all = points[best_point(points, sequences, by_point)];
  for (const auto& s : sequences) {
    cv.fit_precision20 += by_point[cv.fit_all][s].precision20 / n;
    cv.fit_success_auc += by_point[cv.fit_all][s].success_auc / n;
  }
  return cv;
}

std::string cross_validation_table(const CrossValidation& cv) {
  std::size_t w_seq = 8;
  std::size_t w_point = 6;
  for (const auto& h : cv.held_out) {
    w_seq = std::max(w_seq, h.sequence.size());
    w_point = std::max(w_point, h.chosen.size());
  }
  std::string out = fmt::format("{:<{}}  {:<{}}  precision20  success_auc\n", "sequence", w_seq,
                                "chosen without it", w_point);
  for (const auto& h : cv.held_out) {
    out += fmt::format("{:<{}}  {:<{}}  {:>11.4f}  {:>11.4f}\n", h.sequence, w_seq, h.chosen, w_point, h.precision20,
                       h.success_auc);
  }
  out += fmt::format("cross-validated mean: precision20 {:.4f}, success AUC {:.4f}\n", cv.precision20, cv.success_auc);
  out += fmt::format("fit on all ({}): precision20 {:.4f}, success AUC {:.4f}\n", cv.fit_all, cv.fit_precision20,
                     cv.fit_success_auc);
  return out;
}

std::string cross_validation_csv(const CrossValidation& cv) {
  std::string out = "sequence,chosen,precision20,success_auc\n";
  for (const auto& h : cv.held_out) {
    out += fmt::format("{},{},{:.4f},{:.4f}\n", h.sequence, h.chosen, h.precision20, h.success_auc);
  }
  out += fmt::format("cross-validated mean,,{:.4f},{:.4f}\n", cv.precision20, cv.success_auc);
  out += fmt::format("fit-on-all,{},{:.4f},{:.4f}\n", cv.fit_all, cv.fit_precision20, cv.fit_success_auc);
  return out;
}

}  // namespace skytrack::eval
