// skytrack-payload: everything is built here and passed down by reference (STYLE.md 7). Two threads:
// main runs the event loop (links, telemetry, timers, signals); FrameLoopThread runs capture →
// tracker → control law → driver. SIGINT/SIGTERM stop the loop, the frame thread is joined, the
// counters are printed, and the signing state is saved.
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <skytrack/camera/camera.hpp>
#include <skytrack/camera/uri.hpp>
#include <skytrack/gimbal/factory.hpp>
#include <skytrack/gimbal/sim_gimbal.hpp>
#include <skytrack/payload/config.hpp>
#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/payload/ground_link.hpp>
#include <skytrack/payload/stored_template.hpp>
#include <skytrack/payload/tunables.hpp>
#include <skytrack/protocol/replay_state.hpp>
#include <skytrack/shared/endpoint.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/shared/logging.hpp>
#include <skytrack/shared/main_guard.hpp>
#include <skytrack/shared/version.hpp>
#include <skytrack/sim/simulator.hpp>
#include <skytrack/video/stream.hpp>

#include "options.hpp"

namespace sp = skytrack::payload;

namespace {

int fail(const std::string& what) {
  std::fprintf(stderr, "skytrack-payload: %s\n", what.c_str());
  return 2;
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

// The sim's own car as the camera sees it, written when the configured file is absent.
std::optional<std::string> generate_sim_template(const sp::PayloadConfig& c) {
  auto parsed = skytrack::camera::parse_camera_uri(c.camera.uri);
  if (!parsed) return parsed.error().message();
  skytrack::sim::SimConfig sim = skytrack::sim::default_sim_config();
  if (!parsed->body.empty()) {
    auto loaded = skytrack::sim::load_sim_config(parsed->body);
    if (!loaded) return "bad sim config:\n" + skytrack::config::to_string(loaded.error());
    sim = *loaded;
  }
  skytrack::sim::SimError err;
  const cv::Mat patch = skytrack::sim::snapshot_template(sim, 0.0, 4, &err);
  if (patch.empty()) return "cannot cut the template from the sim: " + err.message();
  const std::filesystem::path out{c.mode.template_file};
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  if (!cv::imwrite(out.string(), patch)) return "mode.template: cannot write " + out.string();
  return std::nullopt;
}

int run(int argc, char** argv) {
  // Block the stop signals before any thread exists (OpenCV starts its pool as soon as an image is
  // processed, e.g. the stored template made from the sim): every thread inherits the mask, so SIGINT and
  // SIGTERM reach only the event loop's signalfd and the payload stops cleanly instead of dying.
  {
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  }
  const auto parsed = sp::parse_options(argc, argv);
  if (!parsed.options) {
    std::fputs(parsed.output.c_str(), parsed.exit_code == 0 ? stdout : stderr);
    return parsed.exit_code;
  }
  const sp::Options& opt = *parsed.options;
  if (opt.show_version) {
    std::printf("%.*s\n", static_cast<int>(skytrack::version_string().size()), skytrack::version_string().data());
    return 0;
  }

  // --- configuration ---
  sp::PayloadConfig config;
  if (!opt.config_file.empty()) {
    auto loaded = sp::load_config(opt.config_file);
    if (!loaded) return fail("bad configuration:\n" + skytrack::config::to_string(loaded.error()));
    config = *loaded;
  }
  if (auto problems = sp::apply_options(opt, config); !problems.empty()) {
    return fail("bad configuration (with the command-line options):\n" +
                skytrack::config::to_string(skytrack::config::from_field_errors(problems, "")));
  }
  auto level = skytrack::config::parse_log_level(opt.log_level);
  auto log = skytrack::config::make_console_logger("payload", level ? *level : spdlog::level::info);

  sp::ParamTable params;
  // (Filled below; --list-params needs only the table.)

  // --- stored template ---
  cv::Mat stored_template;
  if (!config.mode.template_file.empty()) {
    if (!std::filesystem::exists(config.mode.template_file) && config.mode.generate_template_from_sim) {
      if (auto err = generate_sim_template(config)) return fail(*err);
      log->info("wrote the sim's target as the stored template {}", config.mode.template_file);
    }
    auto loaded = sp::load_stored_template(config.mode.template_file);
    if (!loaded) return fail(loaded.error());
    stored_template = std::move(*loaded);
  }

  // --- signing ---
  std::optional<skytrack::protocol::SigningKey> key;
  if (!config.signing.key_file.empty()) {
    auto k = skytrack::protocol::SigningKey::load(config.signing.key_file);
    if (k) {
      key = *k;
    } else if (k.error() == skytrack::protocol::KeyError::not_found) {
      log->warn("signing.key_file {} not found{}", config.signing.key_file,
                config.signing.required ? ": every uplink frame will be refused (make one with `skytrack-gcs keygen --out FILE`)"
                                        : "");
    } else {
      return fail("signing.key_file " + config.signing.key_file + ": " +
                  std::string{skytrack::protocol::to_string(k.error())});
    }
  } else if (config.signing.required) {
    log->warn("no signing key: every uplink frame will be refused (signing.key_file, --key or --no-signing)");
  }

  skytrack::SystemClock clock;
  auto loop_or = skytrack::link::EventLoop::create(clock);
  if (!loop_or) return fail("event loop: " + loop_or.error().message());
  auto& loop = **loop_or;
  // Before any thread starts, so every thread inherits the blocked signals.
  auto signals = skytrack::link::SignalWatcher::create(loop, {SIGINT, SIGTERM}, [&loop, &log](int sig) {
    log->info("signal {}: stopping", sig);
    loop.stop();
  });
  if (!signals) return fail("signals: " + signals.error().message());

  std::optional<skytrack::protocol::Signer> signer;
  std::filesystem::path state = config.signing.state_file;
  if (state.empty()) state = config.signing.key_file + ".payload-state";
  // With a key both links are signed, each with its own link id and timestamp stream: link 0 the
  // pass-through (timestamps in `state`), link 1 the downlink (timestamps in <state>.downlink).
  std::optional<skytrack::protocol::Signer> downlink_signer;
  if (key) {
    auto s = skytrack::protocol::Signer::create(*key, 0, clock, state);
    if (!s) return fail("signing.state_file " + skytrack::protocol::describe(s.error(), state));
    signer.emplace(std::move(*s));
    const std::filesystem::path down_state = state.string() + ".downlink";
    auto d = skytrack::protocol::Signer::create(*key, 1, clock, down_state);
    if (!d) return fail("signing state " + skytrack::protocol::describe(d.error(), down_state));
    downlink_signer.emplace(std::move(*d));
  }

  // --- gimbal ---
  auto driver_or = skytrack::gimbal::make_driver(config.gimbal, clock.now());
  if (!driver_or) return fail("gimbal: " + driver_or.error().message);
  auto& driver = **driver_or;
  auto* sim_gimbal = dynamic_cast<skytrack::gimbal::SimGimbal*>(&driver);

  // --- camera ---
  std::ofstream truth;
  if (!opt.truth_csv.empty()) {
    truth.open(opt.truth_csv);
    if (!truth) return fail("--truth-csv: cannot write " + opt.truth_csv);
    truth << skytrack::sim::TruthCsv::header() << "\n";
  }
  // Where each crop: frame's window lay over its source frame (the real-footage closed loop scores against
  // the source's ground truth through it).
  std::ofstream crops;
  if (!opt.crop_csv.empty()) {
    const auto uri = skytrack::camera::parse_camera_uri(config.camera.uri);
    if (uri && uri->kind != skytrack::camera::CameraKind::crop) {
      return fail("--crop-csv: the camera " + config.camera.uri + " is not a crop: camera");
    }
    crops.open(opt.crop_csv);
    if (!crops) return fail("--crop-csv: cannot write " + opt.crop_csv);
    crops << "frame_id,source_index,x,y,width,height,source_width,source_height\n";
  }
  skytrack::camera::CameraOptions cam_opts;
  cam_opts.pacing = skytrack::camera::Pacing::realtime;
  cam_opts.timeout_ms = config.camera.capture_timeout_ms;
  if (truth.is_open()) {
    cam_opts.on_sim_truth = [&truth](std::uint64_t id, const skytrack::sim::GroundTruth& t) {
      truth << skytrack::sim::TruthCsv::line(id, t) << "\n" << std::flush;
    };
  }
  if (crops.is_open()) {
    cam_opts.on_crop_window = [&crops](const skytrack::camera::CropWindow& w) {
      crops << w.frame_id << ',' << w.source_index << ',' << w.window_px.x << ',' << w.window_px.y << ','
            << w.window_px.width << ',' << w.window_px.height << ',' << w.source_size.width << ','
            << w.source_size.height << "\n"
            << std::flush;
    };
  }
  skytrack::camera::PointingSource pointing = [&driver, sim_gimbal](skytrack::MonoTime t) {
    if (sim_gimbal != nullptr) {
      sim_gimbal->step(t);
      const auto a = sim_gimbal->true_attitude();
      return skytrack::camera::Pointing{a.pan_rad, a.tilt_rad};
    }
    const auto a = driver.attitude();
    return skytrack::camera::Pointing{a.pan_rad, a.tilt_rad};
  };
  auto camera_or = skytrack::camera::open_camera(config.camera.uri, cam_opts, clock, pointing);
  if (!camera_or) return fail(camera_or.error().message());
  auto& camera = **camera_or;
  const auto info = camera.info();
  log->info("{}; camera {} {}x{} at {:.1f} fps; gimbal {}", skytrack::version_string(), info.uri, info.width_px,
            info.height_px, info.fps, driver.capabilities().backend);
  const sp::FrameRingLimits ring{config.frame_buffer.keep_s, config.frame_buffer.recent_s,
                                 static_cast<std::size_t>(config.frame_buffer.max_mib * 1024.0 * 1024.0)};
  if (auto refusal = sp::ring_refusal(ring, info.width_px, info.height_px)) return fail(*refusal);
  if (!stored_template.empty()) {
    if (auto bad = sp::check_template(stored_template, {info.width_px, info.height_px}, sp::SelectionRules{})) {
      return fail("mode.template " + config.mode.template_file + ": " + std::string{sp::to_string(*bad)});
    }
  }

  // --- links ---
  auto open_link = [](const std::string& field, const std::string& text)
      -> skytrack::expected<skytrack::link::OpenEndpoint, std::string> {
    auto spec = skytrack::link::parse_endpoint(text);
    if (!spec) return skytrack::unexpected(field + ": " + spec.error().message);
    auto ep = skytrack::link::open_endpoint(*spec);
    if (!ep) return skytrack::unexpected(field + " " + text + ": " + ep.error().message());
    return std::move(*ep);
  };
  auto uplink = open_link("links.uplink", config.links.uplink);
  if (!uplink) return fail(uplink.error());
  auto downlink = open_link("links.downlink", config.links.downlink);
  if (!downlink) return fail(downlink.error());
  if (!uplink->pty_path().empty()) log->info("uplink pseudo-terminal: {}", uplink->pty_path());
  log->info("uplink {}, downlink {}, signing {}", uplink->transport().describe(), downlink->transport().describe(),
            config.signing.required ? "required" : "optional");

  // --- the loop and the ground side ---
  // The tracker compensates the gimbal's own image motion, so its velocity excludes it: the law must
  // not add the gimbal rate to it (FrameLoop does the same; here so GMB_FF_RAW reports what is used).
  if (config.tracker.params.use_image_shift) config.control.ff_raw_image = 0.0;
  sp::LoopStats stats;
  sp::PayloadStation* ground = nullptr;  // set once the station exists; frame-loop events before are dropped
  sp::FrameLoopSettings fs;
  fs.tracker = config.tracker.params;
  fs.control = config.control;
  fs.ring = ring;
  fs.selection.max_target_speed_px_s = config.frame_buffer.max_target_speed_px_s;
  fs.selection.min_window_px = config.frame_buffer.min_window_px;
  fs.setpoint_timeout = std::chrono::milliseconds{config.watchdogs.setpoint_timeout_ms};
  fs.frames_hz = config.telemetry.frames_hz;
  fs.frame_jpeg_quality = config.telemetry.frame_jpeg_quality;
  fs.frame_max_width = config.telemetry.frame_max_width;
  fs.hfov_deg = config.camera.fov_h_deg;
  fs.ask_manager = config.gimbal_role.role == sp::GimbalRole::device;
  sp::FrameLoop frames{fs, camera, driver, clock, stats, [&loop, &ground](sp::LoopEvent e) {
                         loop.post([&ground, e = std::move(e)]() mutable {
                           if (ground != nullptr) ground->on_loop_event(std::move(e));
                         });
                       }};
  if (auto err = sp::add_tunables(
          params, config.control, config.tracker.params,
          [&frames](const std::string& n, double v) { frames.push(sp::ControlParamRequest{n, v}); },
          [&frames](const skytrack::tracking::Params& p) { frames.push(sp::TrackerParamsRequest{p}); })) {
    return fail("parameters: " + *err);
  }
  // Declared before the frame thread, so it outlives the loop that offers it frames.
  std::unique_ptr<skytrack::video::VideoStream> video;
  if (config.video.enabled && !opt.list_params) {
    auto v = skytrack::video::VideoStream::open(config.video, {info.width_px, info.height_px}, clock);
    if (!v) return fail(v.error());
    video = std::move(*v);
    frames.set_video_sink(video.get());
    log->info("video: {} H.264 {}x{} at {:g} fps, {} kbit/s, track box {}", video->uri(), video->size().width,
              video->size().height, config.video.fps, config.video.bitrate_kbps,
              config.video.burn_in ? "burned in" : "not drawn");
  }
  if (opt.list_params) {
    for (const auto& s : params.specs()) {
      std::printf("%-16s %-6s [%g, %g] default %g  %s\n", s.name.c_str(), sp::is_integer(s.type) ? "int32" : "float",
                  s.min, s.max, s.default_value, s.description.c_str());
    }
    return 0;
  }
  sp::GroundLinkSettings gs;
  auto& st = gs.station;
  st.identity = {static_cast<std::uint8_t>(config.system_id), static_cast<std::uint8_t>(config.camera_component),
                 static_cast<std::uint8_t>(config.gimbal_component)};
  st.telemetry = config.telemetry;
  st.watchdogs = config.watchdogs;
  st.template_store_path = config.mode.template_file;
  st.selection = fs.selection;
  st.gimbal_role = config.gimbal_role.role;
  st.gimbal_manager = {static_cast<std::uint8_t>(config.gimbal_role.manager_system != 0 ? config.gimbal_role.manager_system
                                                                                         : config.system_id),
                       static_cast<std::uint8_t>(config.gimbal_role.manager_component)};
  st.video = sp::announce(config.video, info.width_px, info.height_px,
                          config.camera.fov_h_deg > 0 ? config.camera.fov_h_deg : info.hfov_deg, "");
  gs.signing_required = config.signing.required;
  gs.uplink_bits_per_second = config.links.uplink_bps;
  sp::PayloadStation station{gs.station, clock, frames, params, driver.capabilities(), log};
  sp::GroundLink ground_link{gs, loop, uplink->transport(), downlink->transport(), station, key,
                             signer ? &*signer : nullptr, downlink_signer ? &*downlink_signer : nullptr};
  ground = &station;
  // Before start(): the first frame received is checked against what the last run saw.
  std::unique_ptr<skytrack::protocol::ReplayState> replay_state;
  if (key) {
    auto r = skytrack::protocol::ReplayState::open(state,
                                                   {{"uplink", ground_link.verifier(sp::LinkId::uplink)},
                                                    {"downlink", ground_link.verifier(sp::LinkId::downlink)}},
                                                   loop);
    if (!r) return fail("signing replay state " + r.error());
    replay_state = std::move(*r);
  }
  if (auto ok = ground_link.start(); !ok) return fail("links: " + ok.error().message());

  if (!stored_template.empty() && config.mode.autostart) {
    frames.push(sp::TemplateRequest{stored_template, sp::TemplateSource::stored, true, std::nullopt});
    log->info("autonomous mode: searching for {} from the first frame", config.mode.template_file);
  }
  if (config.stats.print_interval_s > 0) {
    loop.call_every(std::chrono::nanoseconds{static_cast<std::int64_t>(config.stats.print_interval_s * 1e9)},
                    [&] { log->info("stats: {}", sp::to_string(stats.window(clock.now()))); });
  }
  if (opt.duration_s > 0) {
    loop.call_after(std::chrono::nanoseconds{static_cast<std::int64_t>(opt.duration_s * 1e9)}, [&] { loop.stop(); });
  }

  const auto start = clock.now();
  const double cpu_start = cpu_seconds();
  {
    sp::FrameLoopThread frame_thread{frames};
    loop.run();
    frame_thread.stop();
  }
  const double wall_s = skytrack::seconds_between(start, clock.now());
  const double cpu_s = cpu_seconds() - cpu_start;
  const auto total = stats.total(clock.now());
  std::fprintf(stderr, "skytrack-payload: total: %s\n", sp::to_string(total).c_str());
  std::fprintf(stderr, "skytrack-payload: cpu %.2f s in %.2f s wall (%.0f%% of one core)\n", cpu_s, wall_s,
               wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0);
  std::fprintf(stderr, "skytrack-payload: links: %s\n", ground_link.describe_counters().c_str());
  if (video) {
    const auto v = video->stats();
    std::fprintf(stderr,
                 "skytrack-payload: video: offered %llu, skipped for rate %llu, dropped (encoder busy) %llu, "
                 "no viewer %llu, encoded %llu (%llu B); offer() on the frame loop mean %.1f us, max %.1f us\n",
                 static_cast<unsigned long long>(v.offered), static_cast<unsigned long long>(v.skipped_rate),
                 static_cast<unsigned long long>(v.dropped_busy), static_cast<unsigned long long>(v.no_viewer),
                 static_cast<unsigned long long>(v.encoded), static_cast<unsigned long long>(v.encoded_bytes),
                 v.offered > 0 ? static_cast<double>(v.offer_ns_total) / static_cast<double>(v.offered) / 1e3 : 0.0,
                 static_cast<double>(v.offer_ns_max) / 1e3);
  }
  const auto& ring_now = frames.ring();  // the frame thread has stopped
  std::fprintf(stderr, "skytrack-payload: frame ring: %llu frames captured, high water %.1f MiB of %.1f MiB, %zu held\n",
               static_cast<unsigned long long>(frames.frames()), static_cast<double>(ring_now.high_water_bytes()) / 1048576.0,
               static_cast<double>(ring.max_bytes) / 1048576.0, ring_now.size());
  if (signer && !signer->save_state()) log->warn("signing state {} could not be saved at exit", state.string());
  if (downlink_signer && !downlink_signer->save_state()) {
    log->warn("signing state {}.downlink could not be saved at exit", state.string());
  }
  if (replay_state) {
    replay_state->save();
    if (replay_state->failed_saves() > 0) {
      log->warn("the signing replay state could not be saved {} time(s) beside {}", replay_state->failed_saves(),
                state.string());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-payload", [&] { return run(argc, argv); });
}
