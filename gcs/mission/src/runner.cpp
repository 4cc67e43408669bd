#include "skytrack/gcs/mission/runner.hpp"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>

#include "skytrack/shared/image_header.hpp"

namespace skytrack::gcs {

namespace {
std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>{s});
}
std::string fmt_s(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f s", s);
  return b;
}
StepResult fail(std::string why) { return StepResult{false, std::move(why), 0}; }
StepResult pass(std::string what) { return StepResult{true, std::move(what), 0}; }
}  // namespace

expected<transfer::TemplateImage, std::string> load_template_image(const std::filesystem::path& path) {
  // From the header first: cv::imread would decode a 16000 x 16000 PNG (509 MB) before it could be refused.
  if (auto size = check_image_file(path, transfer::template_image_limit()); !size) return unexpected(size.error());
  const cv::Mat grey = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return unexpected(path.string() + ": not a readable image");
  if (grey.cols > 65535 || grey.rows > 65535) return unexpected(path.string() + ": too large");  // replaced since
  transfer::TemplateImage t;
  t.width = static_cast<std::uint16_t>(grey.cols);
  t.height = static_cast<std::uint16_t>(grey.rows);
  t.format = protocol::SkytrackPixelFormat::GREY8;
  const cv::Mat cont = grey.isContinuous() ? grey : grey.clone();
  t.bytes.assign(cont.datastart, cont.dataend);
  return t;
}

MissionReport MissionRunner::run(const Mission& mission) {
  MissionReport report;
  out_ << "mission " << mission.name << " (" << mission.source.string() << "): " << mission.steps.size()
       << " steps\n";
  for (std::size_t i = 0; i < mission.steps.size(); ++i) {
    const Step& step = mission.steps[i];
    station_.station().event("mission step " + std::to_string(i + 1) + ": " + step.describe());
    const auto start = station_.clock().now();
    StepResult r = execute(step);
    r.elapsed_s = seconds_between(start, station_.clock().now());
    out_ << "[" << i + 1 << "/" << mission.steps.size() << "] " << step.describe() << ": "
         << (r.ok ? "ok" : "FAILED") << " (" << fmt_s(r.elapsed_s) << ")" << (r.message.empty() ? "" : ": ")
         << r.message << "\n";
    out_.flush();
    station_.station().event(std::string{"mission step "} + std::to_string(i + 1) + (r.ok ? " ok: " : " FAILED: ") +
                             r.message);
    report.steps.push_back(r);
    if (!r.ok) {
      out_ << "mission FAILED at step " << i + 1 << " (" << step.describe() << "): " << r.message << "\n";
      return report;
    }
  }
  report.ok = true;
  out_ << "mission ok: " << mission.steps.size() << " steps\n";
  return report;
}

StepResult MissionRunner::execute(const Step& step) {
  return std::visit([this](const auto& s) { return run_step(s); }, step.action);
}

StepResult MissionRunner::wait_command(CommandId id, double timeout_s, const std::string& what) {
  auto& gs = station_.station();
  station_.spin_until([&] { return gs.command_outcome(id).has_value(); }, seconds(timeout_s + 0.5));
  const auto o = gs.command_outcome(id);
  if (!o) return fail(what + ": no COMMAND_ACK within " + fmt_s(timeout_s));
  if (!o->accepted()) return fail(what + ": " + o->describe());
  return pass(what + " " + o->describe());
}

StepResult MissionRunner::run_step(const WaitForPayload& s) {
  auto& gs = station_.station();
  const bool ok = station_.spin_until([&] { return gs.payload_seen() && gs.view().camera_information; },
                                      seconds(s.timeout_s));
  if (ok) return pass("payload found");
  if (!gs.payload_seen()) {
    return fail("no HEARTBEAT from the payload camera (system " + std::to_string(1) + ") within " +
                fmt_s(s.timeout_s) + " on the downlink");
  }
  return fail("heartbeats arrive but the payload never answered REQUEST_MESSAGE(CAMERA_INFORMATION) within " +
              fmt_s(s.timeout_s) + " (uplink down?)");
}

StepResult MissionRunner::run_step(const UploadTemplate& s) {
  auto image = load_template_image(s.path);
  if (!image) return fail(image.error());
  auto& gs = station_.station();
  if (auto r = gs.upload_template(std::move(*image)); !r) return fail(r.error());
  station_.spin_until([&] { return !gs.view().upload.active; }, seconds(s.timeout_s));
  const auto& u = gs.view().upload;
  if (u.active) {
    return fail("upload not finished within " + fmt_s(s.timeout_s) + " (" + std::to_string(u.chunks_acked) + "/" +
                std::to_string(u.chunks_total) + " chunks acknowledged)");
  }
  if (u.state != transfer::to_string(transfer::UploadState::Complete)) return fail("upload " + u.state + (u.detail.empty() ? "" : ": " + u.detail));
  return pass(std::to_string(u.chunks_total) + " chunks, " + std::to_string(u.retransmissions) + " resent");
}

StepResult MissionRunner::run_step(const Select& s) {
  auto& gs = station_.station();
  const auto start = station_.clock().now();
  // A frame received after the step began, so the selection refers to what the camera sees now.
  const bool have = station_.spin_until(
      [&] { return gs.latest_frame().has_value() && gs.latest_frame()->received >= start; }, seconds(s.timeout_s));
  if (!have) return fail("no sampled frame received within " + fmt_s(s.timeout_s));
  const auto& f = *gs.latest_frame();
  const int fw = f.header.width, fh = f.header.height;
  PixelRect box = s.centre_box ? PixelRect{fw / 2 - s.w / 2, fh / 2 - s.h / 2, s.w, s.h} : PixelRect{s.x, s.y, s.w, s.h};
  if (box.x < 0 || box.y < 0 || box.x + box.w > fw || box.y + box.h > fh) {
    return fail("box " + std::to_string(box.x) + "," + std::to_string(box.y) + " " + std::to_string(box.w) + "x" +
                std::to_string(box.h) + " is outside frame " + std::to_string(f.header.frame_id) + " (" +
                std::to_string(fw) + "x" + std::to_string(fh) + ")");
  }
  const auto id = gs.select(f.header.frame_id, box, fw, fh);
  const double left = s.timeout_s - seconds_between(start, station_.clock().now());
  station_.spin_until([&] { return gs.selection_outcome(id).has_value(); }, seconds(std::max(1.0, left)));
  const auto o = gs.selection_outcome(id);
  if (!o) return fail("no SKYTRACK_SELECTION_RESULT for frame " + std::to_string(f.header.frame_id));
  if (!o->accepted()) return fail("payload answered " + o->describe() + " for frame " + std::to_string(f.header.frame_id));
  return pass("frame " + std::to_string(f.header.frame_id) + " accepted");
}

StepResult MissionRunner::run_step(const StartTracking& s) {
  auto& gs = station_.station();
  if (s.rectangle) {
    const auto& r = *s.rectangle;
    return wait_command(gs.track_rectangle(r[0], r[1], r[2], r[3], s.timeout_s), s.timeout_s, "CAMERA_TRACK_RECTANGLE");
  }
  const auto& p = s.point.value_or(std::array<double, 2>{0.5, 0.5});
  return wait_command(gs.track_point(p[0], p[1], s.radius, s.timeout_s), s.timeout_s, "CAMERA_TRACK_POINT");
}

StepResult MissionRunner::run_step(const StopTracking& s) {
  return wait_command(station_.station().stop_tracking(s.timeout_s), s.timeout_s, "CAMERA_STOP_TRACKING");
}

StepResult MissionRunner::run_step(const PointGimbal& s) {
  auto& gs = station_.station();
  if (s.pitch_deg || s.yaw_deg) {
    auto r = wait_command(gs.point_gimbal(s.pitch_deg.value_or(std::nan("")), s.yaw_deg.value_or(std::nan("")),
                                          s.timeout_s),
                          s.timeout_s, "DO_GIMBAL_MANAGER_PITCHYAW");
    if (r.ok && s.duration_s > 0) station_.spin_until([] { return false; }, seconds(s.duration_s));
    return r;
  }
  const auto before = gs.setpoints_sent();
  gs.set_manual_rates(ManualRates{s.pitch_rate.value_or(0.0), s.yaw_rate.value_or(0.0)});
  station_.spin_until([] { return false; }, seconds(s.duration_s));
  gs.set_manual_rates({});
  station_.spin_until([] { return false; }, std::chrono::milliseconds{100});  // lets the zero go out
  const auto sent = gs.setpoints_sent() - before;
  if (sent < 2) return fail("only " + std::to_string(sent) + " setpoints left in " + fmt_s(s.duration_s));
  return pass(std::to_string(sent) + " setpoints");
}

StepResult MissionRunner::run_step(const SetParam& s) {
  auto& gs = station_.station();
  gs.set_parameter(s.name, static_cast<float>(s.value));
  station_.spin_until([&] { return gs.parameter_set_outcome(s.name).has_value(); }, seconds(s.timeout_s));
  const auto o = gs.parameter_set_outcome(s.name);
  if (!o) return fail("no PARAM_VALUE for " + s.name + " within " + fmt_s(s.timeout_s));
  if (!o->refused.empty()) return fail("payload refused " + s.name + ": " + o->refused);
  if (std::abs(o->value - static_cast<float>(s.value)) > 1e-6 * std::max(1.0, std::abs(s.value))) {
    return fail("payload kept " + s.name + " = " + std::to_string(o->value) + " (refused " + std::to_string(s.value) + ")");
  }
  return pass(s.name + " = " + std::to_string(o->value));
}

StepResult MissionRunner::run_step(const WaitForState& s) {
  auto& gs = station_.station();
  const auto start = station_.clock().now();
  const bool ok = station_.spin_until(
      [&] {
        const auto& v = gs.view();
        return v.tracker.state == s.state && v.last_tracker_status && *v.last_tracker_status >= start;
      },
      seconds(s.timeout_s));
  if (ok) return pass("state " + s.state);
  if (!gs.view().last_tracker_status || *gs.view().last_tracker_status < start) {
    return fail("no tracker status received within " + fmt_s(s.timeout_s));
  }
  return fail("tracker still " + gs.view().tracker.state + " after " + fmt_s(s.timeout_s) + " (wanted " + s.state + ")");
}

StepResult MissionRunner::run_step(const Hold& s) {
  const auto start = station_.clock().now();
  station_.spin_until([] { return false; }, seconds(s.duration_s));
  last_hold_ = {start, station_.clock().now()};
  return pass("");
}

StepResult MissionRunner::run_step(const AssertTelemetry& s) {
  if (!last_hold_) return fail("no hold before this assertion: nothing to judge");
  int total = 0, within = 0;
  for (const auto& sample : station_.station().samples()) {
    if (sample.when < last_hold_->first || sample.when > last_hold_->second) continue;
    ++total;
    if (sample.state == "TRACKING" && std::isfinite(sample.error_px) && sample.error_px <= s.max_error_px) ++within;
  }
  if (total < s.min_samples) {
    return fail("only " + std::to_string(total) + " tracker status samples during the hold (need " +
                std::to_string(s.min_samples) + ")");
  }
  const double pct = 100.0 * within / total;
  char b[160];
  std::snprintf(b, sizeof b, "target within %.0f px of centre in %.1f %% of %d samples (need %.1f %%)", s.max_error_px,
                pct, total, s.min_percent);
  return pct >= s.min_percent ? pass(b) : fail(b);
}

}  // namespace skytrack::gcs
