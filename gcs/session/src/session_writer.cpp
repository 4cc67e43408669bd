#include "skytrack/gcs/session/session_writer.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <vector>

namespace skytrack::gcs {

// One output file opened on first use; a failed file stays closed (nothing retried in the link loop).
struct SessionWriter::File {
  std::filesystem::path path;
  std::FILE* fp = nullptr;
  bool broken = false;
  ~File() {
    if (fp != nullptr) std::fclose(fp);
  }
};

SessionWriter::SessionWriter(std::filesystem::path folder, SessionOptions options)
    : folder_{std::move(folder)}, options_{options} {
  std::error_code ec;
  std::filesystem::create_directories(folder_ / "frames", ec);
  if (ec) fail("cannot create session folder " + folder_.string() + ": " + ec.message());
  csv_ = std::make_unique<File>(File{folder_ / "telemetry.csv"});
  events_ = std::make_unique<File>(File{folder_ / "events.log"});
}

SessionWriter::~SessionWriter() { flush(); }

void SessionWriter::fail(const std::string& what) {
  ++failed_writes_;
  if (!error_ && !error_reported_) error_ = what;
}

std::optional<std::string> SessionWriter::take_error() {
  if (!error_) return std::nullopt;
  error_reported_ = true;
  return std::exchange(error_, std::nullopt);
}

bool SessionWriter::write(File& f, const void* data, std::size_t size) {
  if (f.broken) {
    ++failed_writes_;
    return false;
  }
  if (f.fp == nullptr) {
    f.fp = std::fopen(f.path.c_str(), "ab");
    if (f.fp == nullptr) {
      f.broken = true;
      fail("cannot open " + f.path.string() + ": " + std::strerror(errno));
      return false;
    }
    if (&f == csv_.get() && std::ftell(f.fp) == 0) {
      const std::string header = TelemetryRow::csv_header();
      std::fwrite(header.data(), 1, header.size(), f.fp);
    }
  }
  // Full buffers are pushed out by fwrite itself; ENOSPC surfaces there or at fflush.
  if (std::fwrite(data, 1, size, f.fp) != size || std::fflush(f.fp) != 0) {
    f.broken = true;
    fail("cannot write " + f.path.string() + ": " + std::strerror(errno));
    return false;
  }
  return true;
}

void SessionWriter::record_mavlink(std::span<const std::uint8_t> frame, WallTime t) {
  if (frame.empty()) return;
  if (tlog_broken_) {
    ++failed_writes_;
    return;
  }
  const auto path = folder_ / "session.tlog";
  if (!tlog_) {
    auto w = protocol::TlogWriter::open(path, true);
    if (!w) {
      tlog_broken_ = true;
      fail("cannot open " + path.string() + ": " + std::string{protocol::to_string(w.error())} + " (" +
           std::strerror(errno) + ")");
      return;
    }
    tlog_.emplace(std::move(*w));
  }
  // Flushed per record so a full disk shows at once, and a crash loses nothing already received.
  auto r = tlog_->write(to_unix_us(t), frame);
  if (r) r = tlog_->flush();
  if (!r) {
    if (r.error() == protocol::TlogError::not_a_frame) {
      ++failed_writes_;
      return;
    }
    tlog_broken_ = true;
    fail("cannot write " + path.string() + ": " + std::string{protocol::to_string(r.error())} + " (" +
         std::strerror(errno) + ")");
    return;
  }
  ++tlog_records_;
}

void SessionWriter::record_image(std::uint32_t frame_id, std::span<const std::uint8_t> jpeg,
                                 const FrameOverlay& overlay) {
  if (!options_.write_frames && !options_.write_overlays) return;
  char name[32];
  std::snprintf(name, sizeof name, "%08u", frame_id);
  const auto base = folder_ / "frames" / name;
  if (options_.write_frames) {
    File f{base.string() + ".jpg"};
    write(f, jpeg.data(), jpeg.size());
  }
  if (options_.write_overlays) {
    cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(jpeg.size()), CV_8UC1,
                                       const_cast<std::uint8_t*>(jpeg.data())),
                               cv::IMREAD_COLOR);
    if (img.empty()) {
      fail("frame " + std::to_string(frame_id) + ": not a decodable image");
      return;
    }
    draw_overlay(img, overlay);
    std::vector<std::uint8_t> png;
    if (!cv::imencode(".png", img, png)) {
      fail("frame " + std::to_string(frame_id) + ": PNG encoding failed");
      return;
    }
    File f{base.string() + ".png"};
    write(f, png.data(), png.size());
  }
}

void SessionWriter::record_telemetry(const TelemetryRow& row) {
  const std::string line = row.to_csv();
  write(*csv_, line.data(), line.size());
}

void SessionWriter::record_event(std::string_view text, WallTime t) {
  std::string line = iso_time(t) + " " + std::string{text} + "\n";
  write(*events_, line.data(), line.size());
}

void SessionWriter::flush() {
  if (tlog_) (void)tlog_->flush();
  for (File* f : {csv_.get(), events_.get()}) {
    if (f != nullptr && f->fp != nullptr) std::fflush(f->fp);
  }
}

std::string SessionWriter::iso_time(WallTime t) {
  const auto us = to_unix_us(t);
  const std::time_t secs = static_cast<std::time_t>(us / 1000000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(buf + n, sizeof buf - n, ".%03uZ", static_cast<unsigned>((us / 1000) % 1000));
  return buf;
}

std::filesystem::path SessionWriter::new_folder(const std::filesystem::path& root, WallTime t,
                                                std::string_view kind) {
  const std::time_t secs = static_cast<std::time_t>(to_unix_us(t) / 1000000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  auto base = root / (std::string{buf} + "-" + std::string{kind});
  auto candidate = base;
  std::error_code ec;
  for (int i = 2; std::filesystem::exists(candidate, ec) && i < 1000; ++i) {
    candidate = base.string() + "-" + std::to_string(i);
  }
  return candidate;
}

}  // namespace skytrack::gcs
