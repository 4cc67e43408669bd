// skytrack-eval: our tracker presets and OpenCV's trackers side by side on sequences in OTB or TLP
// layout, scored the OTB way (precision at 20 px, success AUC), timed per update() call.
//   skytrack-eval --dataset DIR [--sequences A,B] [--trackers skytrack,paper,csrt,kcf,mosse,mil]
//                 [--scale 0.5] [--threads 1] [--clock wall|cpu] [--fps 30] [--fps-of SEQ=RATE,...]
//                 --out results.csv [--boxes-out DIR] [--plots DIR]
//   skytrack-eval --cross-validate --grid FIELD=V1,V2 [--grid ...] [--cv-base skytrack] [--cv-out cv.csv] ...
//                 (cross_validate.hpp: each sequence scored by the grid point chosen on the others)
// Exit status: 0 done, 1 bad input or a failed run (the message says what), CLI11's codes for bad usage.
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <cstdio>
#include <iostream>
#include <map>
#include <numeric>

// g++ 12 at -O2 reports a false -Wnull-dereference inside CLI11's inlined std::string code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#include <skytrack/shared/main_guard.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

#include "skytrack/eval/cross_validate.hpp"
#include "skytrack/eval/dataset.hpp"
#include "skytrack/eval/plots.hpp"
#include "skytrack/eval/report.hpp"
#include "skytrack/eval/runner.hpp"
#include "skytrack/eval/trackers.hpp"

namespace {

namespace ev = skytrack::eval;

struct Options {
  std::string dataset;
  std::vector<std::string> sequences;
  std::vector<std::string> trackers{"skytrack", "paper", "csrt", "kcf", "mosse", "mil"};
  double scale = 1.0;
  int threads = 1;
  std::string out;
  std::string boxes_out;
  std::string plots;
  double fps = 30.0;
  std::vector<std::string> fps_of;  // "SEQUENCE=RATE"
  std::size_t max_frames = 0;
  std::size_t occlude_frames = 0;
  double occlude_at = 0.5;
  bool quiet = false;
  bool tune_malloc = false;
  std::string clock = "wall";
  bool list_trackers = false;
  bool cross_validate = false;
  std::vector<std::string> grid;  // one "field=v1,v2,..." per axis
  std::string cv_base = "skytrack";
  std::string cv_out;
  bool trackers_given = false;
};

int error(const std::string& message) {
  std::cerr << "skytrack-eval: " << message << "\n";
  return 1;
}

// Progress on stderr, about every 10 % of a sequence: frames done / total and each tracker's mean
// update time so far.
class ProgressPrinter {
 public:
  ProgressPrinter(std::size_t sequence_index, std::size_t sequence_count)
      : prefix_{fmt::format("[{}/{}]", sequence_index + 1, sequence_count)} {}

  void operator()(const ev::Progress& p) {
    const std::size_t decile = p.frames_total ? p.frames_done * 10 / p.frames_total : 10;
    if (decile == last_decile_ && p.frames_done != p.frames_total) return;
    last_decile_ = decile;
    std::string line = fmt::format("{} {}: {}/{} frames", prefix_, p.sequence, p.frames_done, p.frames_total);
    for (const auto& run : p.runs) {
      const double sum = std::accumulate(run.update_ms.begin(), run.update_ms.end(), 0.0);
      const double mean = run.update_ms.empty() ? 0.0 : sum / static_cast<double>(run.update_ms.size());
      line += fmt::format("  {} {:.1f} ms", run.tracker, mean);
    }
    std::cerr << line << std::endl;
  }

 private:
  std::string prefix_;
  std::size_t last_decile_ = static_cast<std::size_t>(-1);
};

// Each sequence's frame rate: --fps-of, else what its name says ("..._10fps_..."), else --fps.
skytrack::expected<std::map<std::string, double>, std::string> frame_rates(const Options& o,
                                                                          const std::vector<ev::Sequence>& sequences) {
  std::map<std::string, double> given;
  for (const auto& item : o.fps_of) {
    const auto eq = item.rfind('=');
    double rate = 0.0;
    try {
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument{item};
      std::size_t used = 0;
      rate = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1 || !(rate > 0.0) || rate > 1000.0) throw std::invalid_argument{item};
    } catch (const std::exception&) {
      return skytrack::unexpected("--fps-of '" + item + "': want SEQUENCE=RATE with 0 < RATE <= 1000");
    }
    given[item.substr(0, eq)] = rate;
  }
  std::map<std::string, double> rates;
  for (const auto& s : sequences) rates[s.name] = given.contains(s.name) ? given[s.name] : s.fps.value_or(o.fps);
  for (const auto& [name, rate] : given) {
    if (!rates.contains(name)) return skytrack::unexpected("--fps-of names '" + name + "', which is not being evaluated");
  }
  return rates;
}

// What runs: the --trackers list, or with --cross-validate the grid's points (and --trackers when given).
skytrack::expected<std::vector<std::string>, std::string> trackers_to_run(const Options& o) {
  if (!o.cross_validate) {
    if (!o.grid.empty()) return skytrack::unexpected(std::string{"--grid needs --cross-validate"});
    return o.trackers;
  }
  if (o.grid.empty()) return skytrack::unexpected(std::string{"--cross-validate needs at least one --grid field=v1,v2,..."});
  std::vector<ev::GridAxis> axes;
  for (const auto& text : o.grid) {
    auto axis = ev::parse_grid_axis(text);
    if (!axis) return skytrack::unexpected(axis.error());
    axes.push_back(std::move(*axis));
  }
  std::vector<std::string> names = ev::grid_trackers(o.cv_base, axes);
  if (o.trackers_given) {
    for (const auto& t : o.trackers) {
      if (std::find(names.begin(), names.end(), t) == names.end()) names.push_back(t);
    }
  }
  return names;
}

// The leave-one-sequence-out figures of the grid's points (cross_validate.hpp), on stdout and --cv-out.
bool cross_validation_report(const Options& o, const std::vector<ev::SequenceRun>& runs) {
  std::vector<ev::GridAxis> axes;
  for (const auto& text : o.grid) axes.push_back(*ev::parse_grid_axis(text));  // checked before the run
  const auto cv = ev::cross_validate(ev::summarise(runs), ev::grid_trackers(o.cv_base, axes));
  if (!cv) {
    (void)error("cross-validation: " + cv.error());
    return false;
  }
  std::cout << "leave-one-sequence-out cross-validation over " << ev::grid_trackers(o.cv_base, axes).size()
            << " grid points (chosen by mean (precision20 + success AUC) / 2 on the other sequences):\n"
            << ev::cross_validation_table(*cv) << "\n";
  if (!o.cv_out.empty()) {
    if (auto ok = ev::write_text(o.cv_out, ev::cross_validation_csv(*cv)); !ok) {
      (void)error(ok.error());
      return false;
    }
  }
  return true;
}

int run(const Options& given) {
  Options o = given;
  if (o.list_trackers) {
    for (const auto& spec : ev::known_trackers()) std::cout << fmt::format("{:<28} {}\n", spec.name, spec.description);
    std::cout << "\nA skytrack preset takes Params fields after colons, e.g. skytrack:kalman_sigma=4:lost_after_misses=20;\n"
              << "fields: " << ev::overridable_fields() << "\n";
    return 0;
  }
  if (o.dataset.empty()) return error("--dataset is required");
  if (o.out.empty()) return error("--out is required");
  auto to_run = trackers_to_run(o);
  if (!to_run) return error(to_run.error());
  o.trackers = std::move(*to_run);
  if (o.trackers.empty()) return error("--trackers is empty");
  for (const auto& name : o.trackers) {
    if (auto made = ev::make_tracker(name); !made) return error(made.error().message());
  }
  if (o.tune_malloc) {
    // Keeps large buffers mapped between calls (tracker-anchors.md: matchTemplate is 1.6-3.7x slower
    // with glibc's defaults). Applies to every tracker in the run alike.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);
  }
  cv::setNumThreads(o.threads);

  auto sequences = ev::load_dataset(o.dataset, o.sequences);
  if (!sequences) return error(sequences.error().message());
  for (const auto& s : *sequences) {
    for (const auto& w : s.warnings) std::cerr << "skytrack-eval: warning: " << w << "\n";
  }
  const auto rates = frame_rates(o, *sequences);
  if (!rates) return error(rates.error());

  ev::RunOptions run_options;
  run_options.scale = o.scale;
  run_options.fps = o.fps;
  run_options.max_frames = o.max_frames;
  run_options.occlude_frames = o.occlude_frames;
  run_options.occlude_at = o.occlude_at;
  run_options.snapshots = o.plots.empty() ? 0 : 4;
  run_options.thread_cpu_time = o.clock == "cpu";
  std::cerr << fmt::format("skytrack-eval: {} sequence(s), trackers {}, scale {}, {} thread(s), {} clock{}\n",
                           sequences->size(), fmt::join(o.trackers, ","), o.scale, o.threads, o.clock,
                           o.tune_malloc ? ", tuned malloc" : "");

  std::vector<ev::SequenceRun> runs;
  for (std::size_t i = 0; i < sequences->size(); ++i) {
    const auto& sequence = (*sequences)[i];
    ProgressPrinter printer{i, sequences->size()};
    run_options.fps = rates->at(sequence.name);
    if (!o.quiet) std::cerr << fmt::format("[{}/{}] {}: {} fps\n", i + 1, sequences->size(), sequence.name, run_options.fps);
    auto result = ev::run_sequence(sequence, o.trackers, run_options,
                                   o.quiet ? std::function<void(const ev::Progress&)>{}
                                           : std::function<void(const ev::Progress&)>{std::ref(printer)});
    if (!result) return error(sequence.name + ": " + result.error().message());
    for (const auto& r : result->runs) {
      if (!r.first_error.empty()) {
        std::cerr << fmt::format("skytrack-eval: {} on {}: {} error(s){}; first: {}\n", r.tracker, sequence.name,
                                 r.init_failed ? 1 : r.update_errors, r.init_failed ? " at init" : "",
                                 r.first_error);
      }
    }
    if (!o.boxes_out.empty()) {
      if (auto ok = ev::write_boxes(o.boxes_out, *result); !ok) return error(ok.error());
    }
    runs.push_back(std::move(*result));
    // Rewritten after every sequence so a long run that is stopped keeps what it measured.
    if (auto ok = ev::write_text(o.out, ev::to_csv(ev::summarise(runs))); !ok) return error(ok.error());
  }
  if (!o.plots.empty()) {
    if (auto ok = ev::write_plots(o.plots, runs); !ok) return error(ok.error());
  }
  if (o.cross_validate && !cross_validation_report(o, runs)) return 1;
  std::cout << "precision20: centre error <= 20 px in original-resolution pixels"
            << (o.scale != 1.0 ? fmt::format(" (tracked at scale {})", o.scale) : std::string{})
            << "; ms = update() per frame (" << (run_options.thread_cpu_time ? "thread CPU time" : "wall time") << ")\n"
            << ev::to_table(ev::summarise(runs));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"skytrack-eval: skytrack's presets and OpenCV's trackers side by side on OTB/TLP sequences"};
  app.add_option("--dataset", o.dataset, "folder of sequence folders (or one sequence folder)");
  app.add_option("--sequences", o.sequences, "only these sequences, comma-separated")->delimiter(',');
  app.add_option("--trackers", o.trackers, "comma-separated; see --list-trackers")->delimiter(',');
  app.add_option("--scale", o.scale, "resize frames by this before tracking (scores stay in original pixels)")
      ->check(CLI::Range(0.05, 4.0));
  app.add_option("--threads", o.threads, "cv::setNumThreads")->check(CLI::Range(1, 256));
  app.add_option("--out", o.out, "results CSV");
  app.add_option("--boxes-out", o.boxes_out, "write DIR/<tracker>/<sequence>.txt, one x,y,w,h per frame");
  app.add_option("--plots", o.plots, "write precision/success plots and annotated frames (PNG) here");
  app.add_option("--fps", o.fps,
                 "frame rate of sequences whose name does not say one (\"..._10fps_...\"): t_s = frame index / fps")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--fps-of", o.fps_of, "SEQUENCE=RATE, comma-separated: that sequence's frame rate")->delimiter(',');
  app.add_option("--max-frames", o.max_frames, "evaluate at most this many frames per sequence (0 = all)");
  app.add_option("--occlude-frames", o.occlude_frames,
                 "hide the target this many frames (its box, grown by half, filled flat; unscored), to test "
                 "losing and re-detecting it")
      ->check(CLI::Range(0, 100000));
  app.add_option("--occlude-at", o.occlude_at, "where the occlusion starts, as a fraction of the frames")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  app.add_option("--clock", o.clock,
                 "time update() by the wall clock or by the calling thread's CPU time (cpu: the load of other "
                 "processes does not count; use with --threads 1)")
      ->check(CLI::IsMember({"wall", "cpu"}));
  app.add_flag("--tune-malloc", o.tune_malloc, "keep glibc from returning big buffers to the kernel on every free");
  app.add_flag("--list-trackers", o.list_trackers, "list the tracker names and exit");
  app.add_flag("--cross-validate", o.cross_validate,
               "leave-one-sequence-out cross-validation of the --grid points of --cv-base");
  app.add_option("--grid", o.grid, "field=v1,v2,... : one axis of the grid (repeat for more)");
  app.add_option("--cv-base", o.cv_base, "the preset the grid varies (default skytrack)");
  app.add_option("--cv-out", o.cv_out, "write the cross-validation table as CSV here");
  CLI11_PARSE(app, argc, argv);
  o.trackers_given = app.count("--trackers") > 0;
  return skytrack::guarded_main("skytrack-eval", [&] { return run(o); });
}
