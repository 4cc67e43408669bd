// skytrack-payload: everything is built here and passed down by reference (STYLE.md 7). Two threads:
// main runs the event loop (links, telemetry, timers, signals); FrameLoopThread runs capture →
// tracker → control law → driver. SIGINT/SIGTERM stop the loop, the frame thread is joined, the
// counters are printed, and the signing state is saved.
//
// run() reads as the payload's life, one named step a line; each step above it builds one thing or says
// the first thing wrong with it. What others hold by reference is declared in run() itself, before its
// holders, so it outlives them.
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

#include "exit_report.hpp"
#include "options.hpp"

namespace sp = skytrack::payload;

namespace {

template <typename T>
using Step = skytrack::expected<T, std::string>;  // what a start-up step built, or why the payload cannot start
using Log = std::shared_ptr<spdlog::logger>;

int fail(const std::string& what) {
  std::fprintf(stderr, "skytrack-payload: %s\n", what.c_str());
  return 2;
}

// Block the stop signals before any thread exists (OpenCV starts its pool as soon as an image is
// processed, e.g. the stored template made from the sim): every thread inherits the mask, so SIGINT and
// SIGTERM reach only the event loop's signalfd and the payload stops cleanly instead of dying.
void block_stop_signals() {
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
}

int print_version() {
  std::printf("%.*s\n", static_cast<int>(skytrack::version_string().size()), skytrack::version_string().data());
  return 0;
}

// The config file (or the built-in defaults) with the command-line overrides applied, validated.
Step<sp::PayloadConfig> configure(const sp::Options& opt) {
  sp::PayloadConfig config;
  if (!opt.config_file.empty()) {
    auto loaded = sp::load_config(opt.config_file);
    if (!loaded) return skytrack::unexpected("bad configuration:\n" + skytrack::config::to_string(loaded.error()));
    config = *loaded;
  }
  if (auto problems = sp::apply_options(opt, config); !problems.empty()) {
    return skytrack::unexpected("bad configuration (with the command-line options):\n" +
                                skytrack::config::to_string(skytrack::config::from_field_errors(problems, "")));
  }
  return config;
}

Log make_logger(const sp::Options& opt) {
  auto level = skytrack::config::parse_log_level(opt.log_level);
  return skytrack::config::make_console_logger("payload", level ? *level : spdlog::level::info);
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

// mode.template loaded (made from the sim first if asked and absent); empty without one.
Step<cv::Mat> prepare_stored_template(const sp::PayloadConfig& config, spdlog::logger& log) {
  if (config.mode.template_file.empty()) return cv::Mat{};
  if (!std::filesystem::exists(config.mode.template_file) && config.mode.generate_template_from_sim) {
    if (auto err = generate_sim_template(config)) return skytrack::unexpected(*err);
    log.info("wrote the sim's target as the stored template {}", config.mode.template_file);
  }
  auto loaded = sp::load_stored_template(config.mode.template_file);
  if (!loaded) return skytrack::unexpected(loaded.error());
  return std::move(*loaded);
}

// signing.key_file; a missing file or no key is a warning (unsigned uplink frames are then refused if
// signing is required), an unreadable one an error.
Step<std::optional<skytrack::protocol::SigningKey>> load_signing_key(const sp::PayloadConfig& config,
                                                                     spdlog::logger& log) {
  if (config.signing.key_file.empty()) {
    if (config.signing.required) {
      log.warn("no signing key: every uplink frame will be refused (signing.key_file, --key or --no-signing)");
    }
    return std::nullopt;
  }
  auto k = skytrack::protocol::SigningKey::load(config.signing.key_file);
  if (k) return *k;
  if (k.error() != skytrack::protocol::KeyError::not_found) {
    return skytrack::unexpected("signing.key_file " + config.signing.key_file + ": " +
                                std::string{skytrack::protocol::to_string(k.error())});
  }
  log.warn("signing.key_file {} not found{}", config.signing.key_file,
           config.signing.required ? ": every uplink frame will be refused (make one with `skytrack-gcs keygen --out FILE`)"
                                   : "");
  return std::nullopt;
}

Step<std::unique_ptr<skytrack::link::SignalWatcher>> stop_on_signals(skytrack::link::EventLoop& loop, const Log& log) {
  auto signals = skytrack::link::SignalWatcher::create(loop, {SIGINT, SIGTERM}, [&loop, &log](int sig) {
    log->info("signal {}: stopping", sig);
    loop.stop();
  });
  if (!signals) return skytrack::unexpected("signals: " + signals.error().message());
  return std::move(*signals);
}

// With a key both links are signed, each with its own link id and timestamp stream: link 0 the
// pass-through (timestamps in `state`), link 1 the downlink (timestamps in <state>.downlink).
struct Signers {
  std::filesystem::path state;
  std::optional<skytrack::protocol::Signer> uplink;
  std::optional<skytrack::protocol::Signer> downlink;
};

Step<Signers> open_signers(const std::optional<skytrack::protocol::SigningKey>& key, const sp::PayloadConfig& config,
                           const skytrack::Clock& clock) {
  Signers s;
  s.state = config.signing.state_file;
  if (s.state.empty()) s.state = config.signing.key_file + ".payload-state";
  if (!key) return s;
  auto up = skytrack::protocol::Signer::create(*key, 0, clock, s.state);
  if (!up) return skytrack::unexpected("signing.state_file " + skytrack::protocol::describe(up.error(), s.state));
  s.uplink.emplace(std::move(*up));
  const std::filesystem::path down_state = s.state.string() + ".downlink";
  auto down = skytrack::protocol::Signer::create(*key, 1, clock, down_state);
  if (!down) return skytrack::unexpected("signing state " + skytrack::protocol::describe(down.error(), down_state));
  s.downlink.emplace(std::move(*down));
  return s;
}

// --truth-csv (sim: ground truth per frame) and --crop-csv (crop: where each frame's window lay over its
// source frame; the real-footage closed loop scores against the source's ground truth through it).
struct Recorders {
  std::ofstream truth;
  std::ofstream crops;
};

Step<std::unique_ptr<Recorders>> open_recorders(const sp::Options& opt, const sp::PayloadConfig& config) {
  auto r = std::make_unique<Recorders>();
  if (!opt.truth_csv.empty()) {
    r->truth.open(opt.truth_csv);
    if (!r->truth) return skytrack::unexpected("--truth-csv: cannot write " + opt.truth_csv);
    r->truth << skytrack::sim::TruthCsv::header() << "\n";
  }
  if (!opt.crop_csv.empty()) {
    const auto uri = skytrack::camera::parse_camera_uri(config.camera.uri);
    if (uri && uri->kind != skytrack::camera::CameraKind::crop) {
      return skytrack::unexpected("--crop-csv: the camera " + config.camera.uri + " is not a crop: camera");
    }
    r->crops.open(opt.crop_csv);
    if (!r->crops) return skytrack::unexpected("--crop-csv: cannot write " + opt.crop_csv);
    r->crops << "frame_id,source_index,x,y,width,height,source_width,source_height\n";
  }
  return r;
}

skytrack::camera::CameraOptions camera_options(const sp::PayloadConfig& config, Recorders& rec) {
  skytrack::camera::CameraOptions cam_opts;
  cam_opts.pacing = skytrack::camera::Pacing::realtime;
  cam_opts.timeout_ms = config.camera.capture_timeout_ms;
  if (rec.truth.is_open()) {
    cam_opts.on_sim_truth = [&truth = rec.truth](std::uint64_t id, const skytrack::sim::GroundTruth& t) {
      truth << skytrack::sim::TruthCsv::line(id, t) << "\n" << std::flush;
    };
  }
  if (rec.crops.is_open()) {
    cam_opts.on_crop_window = [&crops = rec.crops](const skytrack::camera::CropWindow& w) {
      crops << w.frame_id << ',' << w.source_index << ',' << w.window_px.x << ',' << w.window_px.y << ','
            << w.window_px.width << ',' << w.window_px.height << ',' << w.source_size.width << ','
            << w.source_size.height << "\n"
            << std::flush;
    };
  }
  return cam_opts;
}

// Where the camera looks: the sim gimbal's true attitude (stepped to the frame's time), else the driver's.
skytrack::camera::PointingSource pointing_of(skytrack::gimbal::GimbalDriver& driver) {
  auto* sim_gimbal = dynamic_cast<skytrack::gimbal::SimGimbal*>(&driver);
  return [&driver, sim_gimbal](skytrack::MonoTime t) {
    if (sim_gimbal != nullptr) {
      sim_gimbal->step(t);
      const auto a = sim_gimbal->true_attitude();
      return skytrack::camera::Pointing{a.pan_rad, a.tilt_rad};
    }
    const auto a = driver.attitude();
    return skytrack::camera::Pointing{a.pan_rad, a.tilt_rad};
  };
}

sp::FrameRingLimits ring_limits(const sp::PayloadConfig& config) {
  return {config.frame_buffer.keep_s, config.frame_buffer.recent_s,
          static_cast<std::size_t>(config.frame_buffer.max_mib * 1024.0 * 1024.0)};
}

// The frame ring can hold the camera's frames and the stored template fits its picture.
std::optional<std::string> check_camera_fits(const sp::PayloadConfig& config, const skytrack::camera::CameraInfo& info,
                                             const cv::Mat& stored_template, const sp::FrameRingLimits& ring) {
  if (auto refusal = sp::ring_refusal(ring, info.width_px, info.height_px)) return refusal;
  if (stored_template.empty()) return std::nullopt;
  if (auto bad = sp::check_template(stored_template, {info.width_px, info.height_px}, sp::SelectionRules{})) {
    return "mode.template " + config.mode.template_file + ": " + std::string{sp::to_string(*bad)};
  }
  return std::nullopt;
}

Step<skytrack::link::OpenEndpoint> open_link(const std::string& field, const std::string& text) {
  auto spec = skytrack::link::parse_endpoint(text);
  if (!spec) return skytrack::unexpected(field + ": " + spec.error().message);
  auto ep = skytrack::link::open_endpoint(*spec);
  if (!ep) return skytrack::unexpected(field + " " + text + ": " + ep.error().message());
  return std::move(*ep);
}

struct Links {
  skytrack::link::OpenEndpoint uplink;
  skytrack::link::OpenEndpoint downlink;
};

Step<Links> open_links(const sp::PayloadConfig& config, spdlog::logger& log) {
  auto uplink = open_link("links.uplink", config.links.uplink);
  if (!uplink) return skytrack::unexpected(uplink.error());
  auto downlink = open_link("links.downlink", config.links.downlink);
  if (!downlink) return skytrack::unexpected(downlink.error());
  if (!uplink->pty_path().empty()) log.info("uplink pseudo-terminal: {}", uplink->pty_path());
  log.info("uplink {}, downlink {}, signing {}", uplink->transport().describe(), downlink->transport().describe(),
           config.signing.required ? "required" : "optional");
  return Links{std::move(*uplink), std::move(*downlink)};
}

sp::FrameLoopSettings frame_loop_settings(const sp::PayloadConfig& config, const sp::FrameRingLimits& ring) {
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
  return fs;
}

// Frame-loop events, handed to the event loop's thread; dropped until the station exists.
sp::FrameLoop::EventSink to_station(skytrack::link::EventLoop& loop, sp::PayloadStation*& station) {
  return [&loop, &station](sp::LoopEvent e) {
    loop.post([&station, e = std::move(e)]() mutable {
      if (station != nullptr) station->on_loop_event(std::move(e));
    });
  };
}

// The PARAM_* table; a set value reaches the frame loop as a request on its queue.
std::optional<std::string> add_tunables(sp::ParamTable& params, const sp::PayloadConfig& config, sp::FrameLoop& frames) {
  auto err = sp::add_tunables(
      params, config.control, config.tracker.params,
      [&frames](const std::string& n, double v) { frames.push(sp::ControlParamRequest{n, v}); },
      [&frames](const skytrack::tracking::Params& p) { frames.push(sp::TrackerParamsRequest{p}); });
  if (err) return "parameters: " + *err;
  return std::nullopt;
}

// The H.264 stream when video.enabled, offered every frame by the frame loop; null without it.
Step<std::unique_ptr<skytrack::video::VideoStream>> open_video(const sp::PayloadConfig& config,
                                                               const skytrack::camera::CameraInfo& info,
                                                               const skytrack::Clock& clock, sp::FrameLoop& frames,
                                                               spdlog::logger& log) {
  if (!config.video.enabled) return nullptr;
  auto v = skytrack::video::VideoStream::open(config.video, {info.width_px, info.height_px}, clock);
  if (!v) return skytrack::unexpected(v.error());
  frames.set_video_sink(v->get());
  log.info("video: {} H.264 {}x{} at {:g} fps, {} kbit/s, track box {}", (*v)->uri(), (*v)->size().width,
           (*v)->size().height, config.video.fps, config.video.bitrate_kbps,
           config.video.burn_in ? "burned in" : "not drawn");
  return std::move(*v);
}

int print_params(const sp::ParamTable& params) {
  for (const auto& s : params.specs()) {
    std::printf("%-16s %-6s [%g, %g] default %g  %s\n", s.name.c_str(), sp::is_integer(s.type) ? "int32" : "float",
                s.min, s.max, s.default_value, s.description.c_str());
  }
  return 0;
}

sp::GroundLinkSettings ground_link_settings(const sp::PayloadConfig& config, const sp::SelectionRules& selection,
                                            const skytrack::camera::CameraInfo& info) {
  sp::GroundLinkSettings gs;
  auto& st = gs.station;
  st.identity = {static_cast<std::uint8_t>(config.system_id), static_cast<std::uint8_t>(config.camera_component),
                 static_cast<std::uint8_t>(config.gimbal_component)};
  st.telemetry = config.telemetry;
  st.watchdogs = config.watchdogs;
  st.template_store_path = config.mode.template_file;
  st.selection = selection;
  st.gimbal_role = config.gimbal_role.role;
  st.gimbal_manager = {static_cast<std::uint8_t>(config.gimbal_role.manager_system != 0 ? config.gimbal_role.manager_system
                                                                                         : config.system_id),
                       static_cast<std::uint8_t>(config.gimbal_role.manager_component)};
  st.video = sp::announce(config.video, info.width_px, info.height_px,
                          config.camera.fov_h_deg > 0 ? config.camera.fov_h_deg : info.hfov_deg, "");
  gs.signing_required = config.signing.required;
  gs.uplink_bits_per_second = config.links.uplink_bps;
  return gs;
}

// Opened before the link starts: the first frame received is checked against what the last run saw.
Step<std::unique_ptr<skytrack::protocol::ReplayState>> open_replay_state(bool signed_links, const Signers& signers,
                                                                         sp::GroundLink& ground_link,
                                                                         skytrack::link::EventLoop& loop) {
  if (!signed_links) return nullptr;
  auto r = skytrack::protocol::ReplayState::open(signers.state,
                                                 {{"uplink", ground_link.verifier(sp::LinkId::uplink)},
                                                  {"downlink", ground_link.verifier(sp::LinkId::downlink)}},
                                                 loop);
  if (!r) return skytrack::unexpected("signing replay state " + r.error());
  return std::move(*r);
}

// mode.autostart: the stored template from the first frame; the stats line; --duration.
void schedule(const sp::PayloadConfig& config, const sp::Options& opt, const cv::Mat& stored_template,
              sp::FrameLoop& frames, skytrack::link::EventLoop& loop, sp::LoopStats& stats,
              const skytrack::Clock& clock, const Log& log) {
  if (!stored_template.empty() && config.mode.autostart) {
    frames.push(sp::TemplateRequest{stored_template, sp::TemplateSource::stored, true, std::nullopt});
    log->info("autonomous mode: searching for {} from the first frame", config.mode.template_file);
  }
  if (config.stats.print_interval_s > 0) {
    loop.call_every(std::chrono::nanoseconds{static_cast<std::int64_t>(config.stats.print_interval_s * 1e9)},
                    [&stats, &clock, log] { log->info("stats: {}", sp::to_string(stats.window(clock.now()))); });
  }
  if (opt.duration_s > 0) {
    loop.call_after(std::chrono::nanoseconds{static_cast<std::int64_t>(opt.duration_s * 1e9)},
                    [&loop] { loop.stop(); });
  }
}

void save_signing_state(Signers& signers, skytrack::protocol::ReplayState* replay_state, spdlog::logger& log) {
  const std::string state = signers.state.string();
  if (signers.uplink && !signers.uplink->save_state()) log.warn("signing state {} could not be saved at exit", state);
  if (signers.downlink && !signers.downlink->save_state()) {
    log.warn("signing state {}.downlink could not be saved at exit", state);
  }
  if (replay_state != nullptr) {
    replay_state->save();
    if (replay_state->failed_saves() > 0) {
      log.warn("the signing replay state could not be saved {} time(s) beside {}", replay_state->failed_saves(), state);
    }
  }
}

int run(int argc, char** argv) {
  block_stop_signals();
  const auto parsed = sp::parse_options(argc, argv);
  if (!parsed.options) {
    std::fputs(parsed.output.c_str(), parsed.exit_code == 0 ? stdout : stderr);
    return parsed.exit_code;
  }
  const sp::Options& opt = *parsed.options;
  if (opt.show_version) return print_version();

  auto config = configure(opt);
  if (!config) return fail(config.error());
  const Log log = make_logger(opt);
  auto stored_template = prepare_stored_template(*config, *log);
  if (!stored_template) return fail(stored_template.error());
  const auto key = load_signing_key(*config, *log);
  if (!key) return fail(key.error());

  skytrack::SystemClock clock;
  auto loop_or = skytrack::link::EventLoop::create(clock);
  if (!loop_or) return fail("event loop: " + loop_or.error().message());
  auto& loop = **loop_or;
  const auto signals = stop_on_signals(loop, log);  // before any thread starts, which inherits the blocked signals
  if (!signals) return fail(signals.error());
  auto signers = open_signers(*key, *config, clock);
  if (!signers) return fail(signers.error());

  auto driver_or = skytrack::gimbal::make_driver(config->gimbal, clock.now());
  if (!driver_or) return fail("gimbal: " + driver_or.error().message);
  auto& driver = **driver_or;
  auto recorders = open_recorders(opt, *config);
  if (!recorders) return fail(recorders.error());
  auto camera_or = skytrack::camera::open_camera(config->camera.uri, camera_options(*config, **recorders), clock,
                                                 pointing_of(driver));
  if (!camera_or) return fail(camera_or.error().message());
  auto& camera = **camera_or;
  const auto info = camera.info();
  log->info("{}; camera {} {}x{} at {:.1f} fps; gimbal {}", skytrack::version_string(), info.uri, info.width_px,
            info.height_px, info.fps, driver.capabilities().backend);
  const sp::FrameRingLimits ring = ring_limits(*config);
  if (auto refusal = check_camera_fits(*config, info, *stored_template, ring)) return fail(*refusal);
  auto links = open_links(*config, *log);
  if (!links) return fail(links.error());

  // The tracker compensates the gimbal's own image motion, so its velocity excludes it: the law must
  // not add the gimbal rate to it (FrameLoop does the same; here so GMB_FF_RAW reports what is used).
  if (config->tracker.params.use_image_shift) config->control.ff_raw_image = 0.0;
  sp::LoopStats stats;
  sp::PayloadStation* ground = nullptr;  // set once the station exists
  const sp::FrameLoopSettings fs = frame_loop_settings(*config, ring);
  sp::FrameLoop frames{fs, camera, driver, clock, stats, to_station(loop, ground)};
  sp::ParamTable params;
  if (auto err = add_tunables(params, *config, frames)) return fail(*err);
  if (opt.list_params) return print_params(params);
  auto video = open_video(*config, info, clock, frames, *log);  // before the frame thread, which offers it frames
  if (!video) return fail(video.error());

  const sp::GroundLinkSettings gs = ground_link_settings(*config, fs.selection, info);
  sp::PayloadStation station{gs.station, clock, frames, params, driver.capabilities(), log};
  sp::GroundLink ground_link{gs, loop, links->uplink.transport(), links->downlink.transport(), station, *key,
                             signers->uplink ? &*signers->uplink : nullptr,
                             signers->downlink ? &*signers->downlink : nullptr};
  ground = &station;
  auto replay_state = open_replay_state(key->has_value(), *signers, ground_link, loop);
  if (!replay_state) return fail(replay_state.error());
  if (auto ok = ground_link.start(); !ok) return fail("links: " + ok.error().message());
  schedule(*config, opt, *stored_template, frames, loop, stats, clock, log);

  const sp::RunCost cost = sp::run_until_stopped(frames, loop, clock);
  sp::report_at_exit(cost, stats, clock, ground_link, video->get(), frames, ring);
  save_signing_state(*signers, replay_state->get(), *log);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return skytrack::guarded_main("skytrack-payload", [&] { return run(argc, argv); });
}
