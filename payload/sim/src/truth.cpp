// Ground-truth export and the stored-template snapshot.
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <skytrack/sim/simulator.hpp>
#include <string>

namespace skytrack::sim {

std::string TruthCsv::header() {
  return "frame_id,frame_index,time_s,target_x_px,target_y_px,box_x_px,box_y_px,box_w_px,box_h_px,in_view,"
         "occluded,visible,heading_rad,speed_mps,ground_x_m,ground_y_m,pan_rad,tilt_rad,centring_pan_rad,"
         "centring_tilt_rad,gain,offset,blurred,dropped";
}

std::string TruthCsv::line(std::uint64_t frame_id, const GroundTruth& t) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "%llu,%llu,%.6f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%.6f,%.3f,%.3f,%.3f,%.7f,%.7f,%.7f,%.7f,"
      "%.4f,%.3f,%d,%d",
      static_cast<unsigned long long>(frame_id), static_cast<unsigned long long>(t.frame_index), t.time_s,
      t.target_centre_px.x, t.target_centre_px.y, t.target_box_px.x, t.target_box_px.y, t.target_box_px.width,
      t.target_box_px.height, t.in_view ? 1 : 0, t.occluded ? 1 : 0, t.visible ? 1 : 0, t.target_heading_rad,
      t.target_speed_mps, t.target_ground_m.x, t.target_ground_m.y, t.gimbal.pan_rad, t.gimbal.tilt_rad,
      t.centring.pan_rad, t.centring.tilt_rad, t.illumination_gain, t.illumination_offset, t.blurred ? 1 : 0,
      t.dropped ? 1 : 0);
  return buf;
}

cv::Mat snapshot_template(const SimConfig& config, double time_s, int margin_px, SimError* error) {
  SimConfig clean = config;
  clean.effects = EffectsConfig{};
  clean.effects.illumination.gain_amplitude = 0.0;
  clean.effects.noise_sigma = 0.0;
  auto sim = Simulator::create(clean);
  if (!sim) {
    if (error != nullptr) *error = sim.error();
    return {};
  }
  const Rendered r = sim->render(0, time_s, sim->centring_angles(time_s));
  const cv::Rect2d b = r.truth.target_box_px;
  const cv::Rect box = cv::Rect{cv::Point{cvFloor(b.x) - margin_px, cvFloor(b.y) - margin_px},
                                cv::Point{cvCeil(b.br().x) + margin_px, cvCeil(b.br().y) + margin_px}} &
                       cv::Rect{0, 0, r.image.cols, r.image.rows};
  if (box.empty()) {
    if (error != nullptr) *error = SimError{SimErrc::bad_config, "the target is not in the centred view"};
    return {};
  }
  return r.image(box).clone();
}

}  // namespace skytrack::sim
