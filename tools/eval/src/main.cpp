// skytrack-eval: our tracker presets and OpenCV's trackers side by side on sequences in OTB or TLP
// layout, scored the OTB way (precision at 20 px, success AUC), timed per update() call.
//   skytrack-eval --dataset DIR [--sequences A,B] [--trackers skytrack,paper,csrt,kcf,mosse,mil]
//                 [--scale 0.5] [--threads 1] --out results.csv [--boxes-out DIR] [--plots DIR]
// Exit status: 0 done, 1 bad input or a failed run (the message says what), CLI11's codes for bad usage.
#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <numeric>

// g++ 12 at -O2 reports a false -Wnull-dereference inside CLI11's inlined std::string code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>
#include <opencv2/core/utility.hpp>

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
  std::size_t max_frames = 0;
  bool quiet = false;
  bool tune_malloc = false;
  bool list_trackers = false;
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

int run(const Options& o) {
  if (o.list_trackers) {
    for (const auto& spec : ev::known_trackers()) std::cout << fmt::format("{:<28} {}\n", spec.name, spec.description);
    return 0;
  }
  if (o.dataset.empty()) return error("--dataset is required");
  if (o.out.empty()) return error("--out is required");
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

  ev::RunOptions run_options;
  run_options.scale = o.scale;
  run_options.fps = o.fps;
  run_options.max_frames = o.max_frames;
  run_options.snapshots = o.plots.empty() ? 0 : 4;
  std::cerr << fmt::format("skytrack-eval: {} sequence(s), trackers {}, scale {}, {} thread(s){}\n",
                           sequences->size(), fmt::join(o.trackers, ","), o.scale, o.threads,
                           o.tune_malloc ? ", tuned malloc" : "");

  std::vector<ev::SequenceRun> runs;
  for (std::size_t i = 0; i < sequences->size(); ++i) {
    const auto& sequence = (*sequences)[i];
    ProgressPrinter printer{i, sequences->size()};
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
  std::cout << "precision20: centre error <= 20 px in original-resolution pixels"
            << (o.scale != 1.0 ? fmt::format(" (tracked at scale {})", o.scale) : std::string{})
            << "; ms = update() per frame\n"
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
  app.add_option("--fps", o.fps, "frame rate the trackers are told (t_s = frame index / fps)")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--max-frames", o.max_frames, "evaluate at most this many frames per sequence (0 = all)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
  app.add_flag("--tune-malloc", o.tune_malloc, "keep glibc from returning big buffers to the kernel on every free");
  app.add_flag("--list-trackers", o.list_trackers, "list the tracker names and exit");
  CLI11_PARSE(app, argc, argv);
  return run(o);
}
