// replay SESSION.tlog: the recorded frames are fed through the same GroundStation logic, on a clock
// that follows the log's timestamps, so the CSV and the re-rendered frames match what the console saw.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "commands.hpp"
#include "skytrack/gcs/client/station.hpp"
#include "skytrack/protocol/registry.hpp"
#include "skytrack/protocol/tlog.hpp"

namespace skytrack::gcs {

int replay(const ReplayOptions& o) {
  auto reader = protocol::TlogReader::open(o.tlog);
  if (!reader) {
    std::cerr << "skytrack-gcs replay: " << o.tlog.string() << ": " << protocol::to_string(reader.error()) << "\n";
    return 1;
  }
  std::ofstream csv_file;
  std::ostream* csv = &std::cout;
  if (o.csv) {
    csv_file.open(*o.csv);
    if (!csv_file) {
      std::cerr << "skytrack-gcs replay: cannot write " << o.csv->string() << "\n";
      return 1;
    }
    csv = &csv_file;
  }
  if (o.frames) {
    std::error_code ec;
    std::filesystem::create_directories(*o.frames, ec);
    if (ec) {
      std::cerr << "skytrack-gcs replay: cannot create " << o.frames->string() << ": " << ec.message() << "\n";
      return 1;
    }
  }
  FakeClock clock;
  GcsConfig config;
  GroundStation gs{config, clock};
  // The log's span is the sum of its forward steps: a wall clock stepped back (NTP, a hand-set clock)
  // leaves a record older than the one before it, which moves the replay clock not at all and is counted.
  // A clock stepped forward shows as a gap, named when over a minute (the link may also have been silent).
  std::uint64_t now_us = 0, span_us = 0, steps_back = 0, largest_gap_us = 0, rows = 0, images = 0;
  std::map<std::string, std::uint64_t> counts;
  if (!o.summary) *csv << TelemetryRow::csv_header();
  gs.set_on_tracker([&](const TrackerView&) {
    ++rows;
    if (!o.summary) *csv << telemetry_row(gs.view(), WallTime{std::chrono::microseconds{now_us}}).to_csv();
  });
  gs.set_on_frame([&](const ReceivedFrame& f) {
    ++images;
    if (!o.frames) return;
    cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(f.jpeg.size()), CV_8UC1, const_cast<std::uint8_t*>(f.jpeg.data())),
                               cv::IMREAD_COLOR);
    if (img.empty()) return;
    draw_overlay(img, overlay_from(gs.view().tracker, img.cols, img.rows));
    char name[32];
    std::snprintf(name, sizeof name, "%08u.png", f.header.frame_id);
    cv::imwrite((*o.frames / name).string(), img);
  });
  while (auto rec = reader->next()) {
    if (now_us != 0 && rec->unix_us > now_us) {
      span_us += rec->unix_us - now_us;
      largest_gap_us = std::max(largest_gap_us, rec->unix_us - now_us);
      clock.advance(std::chrono::microseconds{rec->unix_us - now_us});
    } else if (rec->unix_us < now_us) {
      ++steps_back;
    }
    now_us = rec->unix_us;
    const auto* info = protocol::find_message(rec->frame.msgid);
    ++counts[info != nullptr ? std::string{info->name} : std::to_string(rec->frame.msgid)];
    if (auto m = rec->frame.decode()) gs.on_message(*m, rec->frame.sysid, rec->frame.compid);
  }
  const auto& st = reader->stats();
  std::cerr << "replay: " << st.records << " records over " << span_us / 1e6 << " s, " << rows
            << " tracker status rows, " << images << " frames";
  if (steps_back > 0) std::cerr << " (the log's clock stepped back " << steps_back << " time(s))";
  if (largest_gap_us > 60'000'000) std::cerr << " (a gap of " << largest_gap_us / 1e6 << " s without records)";
  if (st.skipped_bytes > 0 || st.truncated_tail) std::cerr << " (skipped " << st.skipped_bytes << " damaged bytes)";
  std::cerr << "\n";
  if (o.summary) {
    for (const auto& [name, n] : counts) std::cout << name << " " << n << "\n";
  }
  return 0;
}

}  // namespace skytrack::gcs
