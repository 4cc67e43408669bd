#include "skytrack/eval/dataset.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

namespace skytrack::eval {
namespace fs = std::filesystem;

std::string_view to_string(Layout layout) {
  switch (layout) {
    case Layout::Otb: return "OTB";
    case Layout::Tlp: return "TLP";
  }
  return "?";
}

std::string_view to_string(DatasetError error) {
  switch (error) {
    case DatasetError::MissingDirectory: return "missing directory";
    case DatasetError::NoSequences: return "no sequences";
    case DatasetError::UnknownSequence: return "unknown sequence";
    case DatasetError::MissingGroundTruth: return "missing ground truth";
    case DatasetError::BadGroundTruthLine: return "bad ground-truth line";
    case DatasetError::NoFrames: return "no frames";
    case DatasetError::NoScoredFrame: return "no scored frame";
  }
  return "?";
}

namespace {

constexpr std::size_t kOtbFields = 4;
constexpr std::size_t kTlpFields = 6;
constexpr std::string_view kGroundTruthFile = "groundtruth_rect.txt";

DatasetFailure fail(DatasetError code, std::string detail) { return DatasetFailure{code, std::move(detail)}; }

bool is_separator(char c) { return c == ',' || c == ' ' || c == '\t' || c == '\r'; }

// Splits on commas, tabs and spaces; a comma next to spaces ("1, 2") is one separator, two commas in a
// row leave an empty field (reported as bad).
std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
  while (i < line.size()) {
    std::size_t end = i;
    while (end < line.size() && !is_separator(line[end])) ++end;
    fields.push_back(line.substr(i, end - i));
    bool comma = false;
    i = end;
    while (i < line.size() && is_separator(line[i])) {
      if (line[i] == ',') {
        if (comma) fields.emplace_back();
        comma = true;
      }
      ++i;
    }
    if (comma && i == line.size()) fields.emplace_back();  // a trailing comma leaves an empty field
  }
  return fields;
}

std::optional<double> parse_number(std::string_view field) {
  if (field.empty()) return std::nullopt;
  if (field.front() == '+') field.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || end != field.data() + field.size() || std::isinf(value)) return std::nullopt;
  return value;
}

bool is_blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

// A box is scored only when all of it is a number and it has an area.
GroundTruthFrame make_frame(double x, double y, double w, double h, bool occluded) {
  GroundTruthFrame frame;
  frame.box = cv::Rect2d{x, y, w, h};
  frame.scored = !occluded && std::isfinite(x) && std::isfinite(y) && std::isfinite(w) && std::isfinite(h) &&
                 w > 0.0 && h > 0.0;
  if (!frame.scored) frame.box = cv::Rect2d{};
  return frame;
}

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp";
}

bool is_sequence_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::is_regular_file(dir / kGroundTruthFile, ec);
}

}  // namespace

expected<GroundTruth, DatasetFailure> parse_ground_truth(std::string_view text, const std::string& source_name) {
  GroundTruth truth;
  std::size_t expected_fields = 0;
  long last_frame_number = 0;
  std::size_t line_number = 0;
  std::size_t pending_blank = 0;  // blank lines are allowed only at the end
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const auto where = [&] { return source_name + " line " + std::to_string(line_number); };
    if (is_blank(line)) {
      ++pending_blank;
      continue;
    }
    if (pending_blank > 0) {
      return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine,
                                       where() + ": follows a blank line (every frame needs a line)"));
    }
    const auto fields = split_fields(line);
    if (expected_fields == 0) {
      if (fields.size() != kOtbFields && fields.size() != kTlpFields) {
        return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine,
                                         where() + ": " + std::to_string(fields.size()) +
                                             " fields, want 4 (OTB x,y,w,h) or 6 (TLP frame,x,y,w,h,occluded)"));
      }
      expected_fields = fields.size();
      truth.layout = expected_fields == kTlpFields ? Layout::Tlp : Layout::Otb;
    }
    if (fields.size() != expected_fields) {
      return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine,
                                       where() + ": " + std::to_string(fields.size()) + " fields, the file's " +
                                           std::string{to_string(truth.layout)} + " layout has " +
                                           std::to_string(expected_fields)));
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto value = parse_number(fields[i]);
      if (!value) {
        return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine, where() + ": field " +
                                                                               std::to_string(i + 1) + " '" +
                                                                               std::string{fields[i]} +
                                                                               "' is not a number"));
      }
      values.push_back(*value);
    }
    if (truth.layout == Layout::Otb) {
      truth.frames.push_back(make_frame(values[0], values[1], values[2], values[3], false));
      continue;
    }
    const double frame_value = values[0];
    const double occluded = values[5];
    if (std::isnan(frame_value) || frame_value != std::floor(frame_value) || frame_value <= last_frame_number) {
      return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine,
                                       where() + ": frame number '" + std::string{fields[0]} +
                                           "' is not an integer above the previous line's " +
                                           std::to_string(last_frame_number)));
    }
    if (occluded != 0.0 && occluded != 1.0) {
      return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine,
                                       where() + ": occluded flag '" + std::string{fields[5]} + "' is not 0 or 1"));
    }
    last_frame_number = static_cast<long>(frame_value);
    // Frames the file skips have no ground truth: they stay unscored.
    truth.frames.resize(static_cast<std::size_t>(last_frame_number - 1));
    truth.frames.push_back(make_frame(values[1], values[2], values[3], values[4], occluded == 1.0));
  }
  if (truth.frames.empty()) {
    return skytrack::unexpected(fail(DatasetError::BadGroundTruthLine, source_name + ": no ground-truth lines"));
  }
  return truth;
}

std::optional<double> frame_rate_from_name(std::string_view name) {
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find_first_of("_-", start);
    if (end == std::string_view::npos) end = name.size();
    std::string_view word = name.substr(start, end - start);
    start = end + 1;
    if (word.size() <= 3 || word.substr(word.size() - 3) != "fps") continue;
    word.remove_suffix(3);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec == std::errc{} && ptr == word.data() + word.size() && value > 0.0 && value <= 1000.0) return value;
  }
  return std::nullopt;
}

expected<Sequence, DatasetFailure> load_sequence(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return skytrack::unexpected(fail(DatasetError::MissingDirectory, dir.string() + " is not a directory"));
  }
  Sequence sequence;
  sequence.dir = dir;
  sequence.name = fs::path{dir}.lexically_normal().filename().string();
  if (sequence.name.empty()) sequence.name = fs::path{dir}.lexically_normal().parent_path().filename().string();
  sequence.fps = frame_rate_from_name(sequence.name);

  const fs::path truth_path = dir / kGroundTruthFile;
  std::ifstream file{truth_path, std::ios::binary};
  if (!file) {
    return skytrack::unexpected(fail(DatasetError::MissingGroundTruth, truth_path.string() + " cannot be read"));
  }
  std::ostringstream text;
  text << file.rdbuf();
  auto truth = parse_ground_truth(text.str(), truth_path.string());
  if (!truth) return skytrack::unexpected(truth.error());
  sequence.layout = truth->layout;

  const fs::path img = dir / "img";
  if (!fs::is_directory(img, ec)) {
    return skytrack::unexpected(fail(DatasetError::NoFrames, img.string() + " is not a directory"));
  }
  for (const auto& entry : fs::directory_iterator{img, ec}) {
    if (entry.is_regular_file() && is_image(entry.path())) sequence.frame_paths.push_back(entry.path());
  }
  if (ec) return skytrack::unexpected(fail(DatasetError::NoFrames, img.string() + ": " + ec.message()));
  if (sequence.frame_paths.empty()) {
    return skytrack::unexpected(fail(DatasetError::NoFrames, img.string() + " holds no jpg/png/bmp images"));
  }
  std::sort(sequence.frame_paths.begin(), sequence.frame_paths.end());

  sequence.truth = std::move(truth->frames);
  if (sequence.truth.size() != sequence.frame_paths.size()) {
    sequence.warnings.push_back(sequence.name + ": " + std::to_string(sequence.frame_paths.size()) +
                                " images but ground truth for " + std::to_string(sequence.truth.size()) +
                                " frames; evaluating the first " +
                                std::to_string(std::min(sequence.truth.size(), sequence.frame_paths.size())));
    const std::size_t n = std::min(sequence.truth.size(), sequence.frame_paths.size());
    sequence.truth.resize(n);
    sequence.frame_paths.resize(n);
  }
  const auto first = std::find_if(sequence.truth.begin(), sequence.truth.end(),
                                  [](const GroundTruthFrame& f) { return f.scored; });
  if (first == sequence.truth.end()) {
    return skytrack::unexpected(fail(DatasetError::NoScoredFrame,
                                     truth_path.string() + ": every frame is occluded or empty"));
  }
  sequence.first_frame = static_cast<std::size_t>(first - sequence.truth.begin());
  return sequence;
}

expected<std::vector<Sequence>, DatasetFailure> load_dataset(const fs::path& dir,
                                                            const std::vector<std::string>& names) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return skytrack::unexpected(fail(DatasetError::MissingDirectory, dir.string() + " is not a directory"));
  }
  std::vector<fs::path> found;
  if (is_sequence_dir(dir)) {
    found.push_back(dir);
  } else {
    for (const auto& entry : fs::directory_iterator{dir, ec}) {
      if (is_sequence_dir(entry.path())) found.push_back(entry.path());
    }
    std::sort(found.begin(), found.end());
  }
  if (found.empty()) {
    return skytrack::unexpected(fail(DatasetError::NoSequences,
                                     dir.string() + " holds no sequence folder (a folder with img/ and " +
                                         std::string{kGroundTruthFile} + ")"));
  }
  std::vector<fs::path> chosen;
  if (names.empty()) {
    chosen = found;
  } else {
    for (const auto& name : names) {
      const auto it = std::find_if(found.begin(), found.end(), [&](const fs::path& p) {
        return p.lexically_normal().filename() == name;
      });
      if (it == found.end()) {
        std::string known;
        for (const auto& p : found) known += (known.empty() ? "" : ", ") + p.filename().string();
        return skytrack::unexpected(
            fail(DatasetError::UnknownSequence, "'" + name + "' is not in " + dir.string() + " (it has: " + known + ")"));
      }
      chosen.push_back(*it);
    }
  }
  std::vector<Sequence> sequences;
  for (const auto& path : chosen) {
    auto sequence = load_sequence(path);
    if (!sequence) return skytrack::unexpected(sequence.error());
    sequences.push_back(std::move(*sequence));
  }
  return sequences;
}

}  // namespace skytrack::eval
