// sim: camera: the simulator rendered at the pacer's frame times, looking where the pointing says.
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "cameras.hpp"
#include "pacer.hpp"

namespace skytrack::camera::detail {
namespace {

class SimCamera final : public Camera {
 public:
  SimCamera(std::string uri, sim::Simulator sim, const CameraOptions& o, const Clock& clock,
            PointingSource pointing)
      : uri_{std::move(uri)},
        sim_{std::move(sim)},
        pointing_{std::move(pointing)},
        on_truth_{o.on_sim_truth},
        grey_{o.grey},
        pacer_{clock, o.pacing, o.fps > 0 ? o.fps : sim_.config().camera.fps, o.timeout_ms} {}

  expected<Frame, CameraError> read() override {
    // A dropped frame is skipped; the id gap shows it. Bounded: drop_probability <= 0.9 (validated).
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const auto n = pacer_.next();
      if (!n)
        return unexpected(
            CameraError{CameraErrc::timeout, uri_, "the clock did not reach the next frame's time"});
      const MonoTime t = pacer_.capture_time(*n);
      const Pointing p = pointing_ ? pointing_(t) : Pointing{};
      sim::Rendered r = sim_.render(*n, pacer_.time_s(*n), {p.pan_rad, p.tilt_rad});
      if (on_truth_) on_truth_(*n + 1, r.truth);
      if (r.truth.dropped) continue;
      if (grey_) cv::cvtColor(r.image, r.image, cv::COLOR_BGR2GRAY);
      return Frame{*n + 1, t, pacer_.capture_wall(*n), std::move(r.image)};
    }
    return unexpected(
        CameraError{CameraErrc::timeout, uri_, "the simulated sensor dropped 1000 frames in a row"});
  }

  CameraInfo info() const override {
    const auto& c = sim_.config().camera;
    return {CameraKind::sim, uri_, c.width_px, c.height_px, pacer_.fps(), c.hfov_deg};
  }

 private:
  std::string uri_;
  sim::Simulator sim_;
  PointingSource pointing_;
  std::function<void(std::uint64_t, const sim::GroundTruth&)> on_truth_;
  bool grey_;
  Pacer pacer_;
};

}  // namespace

expected<std::unique_ptr<Camera>, CameraError> make_sim_camera(std::string uri,
                                                               const std::string& config_path,
                                                               const CameraOptions& options,
                                                               const Clock& clock, PointingSource pointing) {
  sim::SimConfig config = sim::default_sim_config();
  if (!config_path.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(config_path, ec)) {
      return unexpected(
          CameraError{CameraErrc::missing_source, uri, "sim config " + config_path + " does not exist"});
    }
    auto loaded = sim::load_sim_config(config_path);
    if (!loaded) {
      std::string why = config::to_string(loaded.error());
      if (!why.empty()) why.pop_back();  // the last line's '\n'
      return unexpected(CameraError{CameraErrc::sim_config, uri, why});
    }
    config = std::move(*loaded);
  }
  if (options.sim_seed) config.seed = *options.sim_seed;
  auto sim = sim::Simulator::create(config);
  if (!sim) return unexpected(CameraError{CameraErrc::sim_config, uri, sim.error().message()});
  return std::unique_ptr<Camera>{
      std::make_unique<SimCamera>(std::move(uri), std::move(*sim), options, clock, std::move(pointing))};
}

}  // namespace skytrack::camera::detail
