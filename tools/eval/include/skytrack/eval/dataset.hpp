#pragma once
// Tracking sequences on disk, in the two layouts the public benchmarks use. Both are a folder holding
// img/ (frames in name order: jpg, jpeg, png, bmp) and groundtruth_rect.txt, one line per frame:
//   OTB:  x,y,w,h                  top-left corner and size in pixels; commas, tabs or spaces (files
//                                  differ, some mix them); "NaN" or a zero size marks an absent target;
//   TLP:  frame,x,y,w,h,occluded   frame numbers from 1, strictly increasing; occluded=1 marks a hidden
//                                  or out-of-view target.
// The layout is detected per file from the number of fields. A frame is scored only when its ground
// truth is present, not occluded and not empty (w > 0 and h > 0): UAV123's "NaN,NaN,NaN,NaN" (target
// absent) and TLP's occluded=1 lines are unscored, as those benchmarks' own toolkits leave them.
// Frame rate: benchmarks keep it out of the folder, except in names like UAV123's "UAV123_10fps_truck4_1"
// (the 10 fps version of its 30 fps videos); frame_rate_from_name() reads that, the caller picks a
// default for the others.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core/types.hpp>

#include "skytrack/eval/failure.hpp"
#include "skytrack/shared/expected.hpp"

namespace skytrack::eval {

enum class Layout { Otb, Tlp };
[[nodiscard]] std::string_view to_string(Layout layout);

enum class DatasetError {
  MissingDirectory,    // --dataset or a sequence folder does not exist / is not a folder
  NoSequences,         // the dataset folder holds no sequence folder
  UnknownSequence,     // --sequences names a folder that is not there
  MissingGroundTruth,  // a sequence folder without groundtruth_rect.txt
  BadGroundTruthLine,  // a line that is neither layout, or disagrees with the file's layout
  NoFrames,            // img/ missing or without images
  NoScoredFrame,       // nothing to initialise a tracker from
};
[[nodiscard]] std::string_view to_string(DatasetError error);

using DatasetFailure = Failure<DatasetError>;  // the detail names the file (and line) that was wrong

struct GroundTruthFrame {
  cv::Rect2d box;  // pixels of the original frame; meaningful only when scored
  bool scored = false;
};

struct GroundTruth {
  Layout layout = Layout::Otb;
  std::vector<GroundTruthFrame> frames;  // index = frame index from 0 (TLP frame number - 1)
};

// `source_name` only labels errors ("Car4/groundtruth_rect.txt line 17: ...").
[[nodiscard]] expected<GroundTruth, DatasetFailure> parse_ground_truth(std::string_view text,
                                                                        const std::string& source_name);

struct Sequence {
  std::string name;  // the folder's name
  std::filesystem::path dir;
  Layout layout = Layout::Otb;
  std::vector<std::filesystem::path> frame_paths;
  std::vector<GroundTruthFrame> truth;  // same length as frame_paths
  std::size_t first_frame = 0;          // first scored frame: trackers start there
  std::vector<std::string> warnings;    // e.g. image and ground-truth counts differ (the shorter wins)
  std::optional<double> fps;            // frame rate from the folder's name, when it says one
};

// "<N>fps" as one '_'/'-'-separated word of the name (N a positive number up to 1000), e.g. 10 for
// "UAV123_10fps_truck4_1"; nullopt when no word says it.
[[nodiscard]] std::optional<double> frame_rate_from_name(std::string_view name);

[[nodiscard]] expected<Sequence, DatasetFailure> load_sequence(const std::filesystem::path& dir);

// The sequence folders in `dir` (sorted by name), or `dir` itself when it is one sequence; `names`
// selects some of them (empty: all), in the order given.
[[nodiscard]] expected<std::vector<Sequence>, DatasetFailure> load_dataset(
    const std::filesystem::path& dir, const std::vector<std::string>& names);

}  // namespace skytrack::eval
