// The tracker's searches: the paper's rotated-template bank over a frame window, the warp-window search
// (rotation and scale by sampling the frame, the template stays upright), and coarse-to-fine whole-frame
// re-detection over the image pyramid.
#include "tracker_impl.hpp"

#include <skytrack/tracking/detail/matching.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace skytrack::tracking::detail {

namespace {

// The whole-frame search keeps the spectra of its rotated copies while it is LOST: 36 of the coarse
// frame's size (about 5 MiB for a 50x59 target in a 1280x720 frame: a 240x135 coarse frame). A small
// target in a large frame makes a large coarse frame; past this each copy's spectrum is made again
// every frame (one slot).
constexpr std::size_t kMaxCoarseSpectraBytes = std::size_t{32} << 20;
// The whole-frame search's work per frame, in coarse result pixels × copies: 36 copies over 400x225 (a
// 50 px target in 1280x720 at scale 1 is 36 over 371x209).
constexpr double kMaxCoarseWork = 36.0 * 400.0 * 225.0;

// A place the whole-frame search's coarse step found, at the angle of the copy that found it.
struct Candidate {
  double score;
  cv::Point2d at;  // coarse continuous centre
  double angle_deg;
};
using Candidates = std::array<Candidate, 64>;

// Keep the best few, one per place (a place found at several angles keeps its best angle).
void keep_candidate(Candidates& found, int& n_found, const Candidate& c, double min_dist2) {
  for (int f = 0; f < n_found; ++f) {
    const cv::Point2d d = found[static_cast<std::size_t>(f)].at - c.at;
    if (d.dot(d) < min_dist2) {
      if (c.score > found[static_cast<std::size_t>(f)].score) found[static_cast<std::size_t>(f)] = c;
      return;
    }
  }
  if (n_found < static_cast<int>(found.size())) found[static_cast<std::size_t>(n_found++)] = c;
}

// Continuous coordinates one pyramid level down/up (pyrDown puts dst pixel i on src pixel 2i).
cv::Point2d down_levels(cv::Point2d p, int levels) {
  for (int i = 0; i < levels; ++i) p = {(p.x + 0.5) * 0.5, (p.y + 0.5) * 0.5};
  return p;
}
cv::Point2d up_levels(cv::Point2d p, int levels) {
  for (int i = 0; i < levels; ++i) p = {2.0 * p.x - 0.5, 2.0 * p.y - 0.5};
  return p;
}

double wrap_deg(double a) {
  a = std::fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}

}  // namespace

cv::Mat TrackerImpl::view(cv::Mat& buffer, cv::Size size, int type) {
  if (buffer.empty() || buffer.type() != type || buffer.cols < size.width || buffer.rows < size.height) {
    buffer.create(std::max(size.height, buffer.empty() ? 0 : buffer.rows),
                  std::max(size.width, buffer.empty() ? 0 : buffer.cols), type);
  }
  return buffer(cv::Rect(0, 0, size.width, size.height));
}

const cv::Mat& TrackerImpl::level(int L) {
  if (pyr_.size() < static_cast<std::size_t>(L + 1)) pyr_.resize(static_cast<std::size_t>(L + 1));
  pyr_[0] = grey_;
  while (pyr_built_ < L + 1) {
    if (pyr_built_ == 0) {
      pyr_built_ = 1;
      continue;
    }
    cv::pyrDown(pyr_[static_cast<std::size_t>(pyr_built_ - 1)], pyr_[static_cast<std::size_t>(pyr_built_)]);
    ++pyr_built_;
  }
  return pyr_[static_cast<std::size_t>(L)];
}

int TrackerImpl::level_for(double k) const {
  int L = 0;
  int w = std::min(grey_.cols, grey_.rows);
  while (k >= 2.0 && w >= 32) {
    k *= 0.5;
    w /= 2;
    ++L;
  }
  return L;
}

void TrackerImpl::sample_at(cv::Point2d c, double angle_deg, double k, cv::Size size, cv::Mat& out) {
  const int L = level_for(k);
  sample(level(L), down_levels(c, L), angle_deg, k / static_cast<double>(1 << L), size, out);
}

Detection TrackerImpl::search_window_bank(const cv::Rect& window) {
  Detection best;
  if (window.width < bank_size_.width || window.height < bank_size_.height) return best;
  const cv::Mat image = grey_(window);
  const int n = static_cast<int>(bank_.size());
  const double step = 360.0 / n;
  const bool all = params.track_rotation_span_deg >= 180.0 || state == TrackState::Lost || whole_frame_next_;
  const auto threshold = static_cast<float>(params.match_threshold);
  double sum_x = 0.0;
  double sum_y = 0.0;
  double count = 0.0;
  double best_score = -2.0;
  cv::Point2d best_at;
  double best_angle = 0.0;
  const cv::Size rsize(image.cols - bank_size_.width + 1, image.rows - bank_size_.height + 1);
  for (int i = 0; i < n; ++i) {
    const double angle = step * i;
    if (!all && std::abs(wrap_deg(angle - angle_deg_)) > params.track_rotation_span_deg + 1e-9) continue;
    cv::Mat result = view(result_buf_, rsize, CV_32FC1);
    zncc_map(image, bank_[static_cast<std::size_t>(i)], result);
    if (params.detection == DetectionRule::CentroidAboveThreshold) {
      for (int y = 0; y < result.rows; ++y) {
        const float* row = result.ptr<float>(y);
        for (int x = 0; x < result.cols; ++x) {
          if (row[x] >= threshold && std::isfinite(row[x])) {
            sum_x += x;
            sum_y += y;
            count += 1.0;
          }
        }
      }
    }
    const Peak peak = find_peak(result, params.subpixel_peak, params.min_peak_sharpness > 0.0);
    if (peak.score > best_score) {
      best_score = peak.score;
      best_at = peak.location;
      best_angle = angle;
      best.sharpness = peak.sharpness;
    }
  }
  const cv::Point2d half(0.5 * bank_size_.width, 0.5 * bank_size_.height);
  const cv::Point2d origin(window.x, window.y);
  best.score = std::max(best_score, 0.0);
  best.angle_deg = wrap_deg(best_angle);
  best.scale = scale_;
  if (params.detection == DetectionRule::CentroidAboveThreshold) {
    best.found = count > 0.0;  // the paper: centroid of all matching positions, all rotations (sec. IV.A)
    if (best.found) best.centre = origin + cv::Point2d(sum_x / count, sum_y / count) + half;
  } else {
    best.centre = origin + best_at + half;
    best.found = accept(best, params.relative_ratio);
  }
  return best;
}

Detection TrackerImpl::search_window_warp(cv::Point2d centre, double margin_model_px, double angle_centre_deg,
                                          double angle_span_deg, double angle_step_deg, Detection* near,
                                          double near_radius_model_px) {
  Detection best;
  best.score = -2.0;
  if (near != nullptr) {
    *near = Detection{};
    near->score = -2.0;
  }
  const int m = std::max(1, static_cast<int>(std::ceil(margin_model_px)));
  const cv::Size wsize(model_size_.width + 2 * m, model_size_.height + 2 * m);
  const cv::Size rsize(2 * m + 1, 2 * m + 1);
  // ZNCC through BlockZncc (n = 1: plain ZNCC): the templates' spectra are made once, not per window, and
  // each window's once for both templates (bench_tracking BM_WindowScore*: several times matchTemplate's speed).
  blocks_.configure(wsize, model_size_, params.zncc_blocks);
  blocks_.set_template(0, templ_, templ_version_);
  if (params.anchor_weight > 0.0) blocks_.set_template(1, anchor_, anchor_version_);
  const int n_angles = static_cast<int>(std::floor(angle_span_deg / angle_step_deg + 1e-9));
  const int half_scales = params.scale_count / 2;
  double best_adjusted = -1e9;
  for (int ia = -n_angles; ia <= n_angles; ++ia) {
    const double angle = angle_centre_deg + ia * angle_step_deg;
    for (int is = -half_scales; is <= half_scales; ++is) {
      const double s = std::clamp(scale_ * std::pow(params.scale_step, is), params.scale_min, params.scale_max);
      const double k = k_frame_per_model(s);
      cv::Mat window = view(window_buf_, wsize, CV_8UC1);
      sample_at(centre, angle, k, wsize, window);
      cv::Mat result = view(result_buf_, rsize, CV_32FC1);
      blocks_.set_window(window);
      blocks_.map(0, result);
      if (params.anchor_weight > 0.0) {
        cv::Mat anchor_result = view(anchor_result_buf_, rsize, CV_32FC1);
        blocks_.map(1, anchor_result);
        cv::addWeighted(result, 1.0 - params.anchor_weight, anchor_result, params.anchor_weight, 0.0, result);
      }
      const Peak peak = find_peak(result, params.subpixel_peak, params.min_peak_sharpness > 0.0);
      const double adjusted = peak.score - params.scale_penalty * std::abs(is);
      if (adjusted > best_adjusted) {
        best_adjusted = adjusted;
        best.score = peak.score;
        best.sharpness = peak.sharpness;
        best.angle_deg = wrap_deg(angle);
        best.scale = s;
        best.centre = to_frame(centre, angle, k, peak.location - cv::Point2d(m, m));
      }
      if (near != nullptr && ia == 0 && is == 0) {  // at the prediction: the current angle and scale only
        const int r = std::min(m, std::max(1, static_cast<int>(std::ceil(near_radius_model_px))));
        const cv::Rect around(m - r, m - r, 2 * r + 1, 2 * r + 1);
        const Peak local = find_peak(result(around), params.subpixel_peak, params.min_peak_sharpness > 0.0);
        near->centre = to_frame(centre, angle, k, local.location + cv::Point2d(around.x - m, around.y - m));
        near->score = local.score;
        near->sharpness = local.sharpness;
        near->angle_deg = wrap_deg(angle);
        near->scale = s;
      }
    }
  }
  best.found = accept(best, params.relative_ratio);
  return best;
}

Detection TrackerImpl::redetect_whole_frame(std::vector<Detection>* refined) {
  if (refined != nullptr) refined->clear();
  if (!params.warp_window || params.pyramid_levels == 0) {
    const bool was = whole_frame_next_;
    whole_frame_next_ = true;  // search_window_bank: all rotations
    Detection d = search_window_bank(cv::Rect(0, 0, grey_.cols, grey_.rows));
    whole_frame_next_ = was;
    if (refined != nullptr && d.score > -2.0) refined->push_back(d);
    return d;
  }
  // Coarse level j: the bank halved j times, no side under pyramid_min_template_px.
  int j = 0;
  while (j < params.pyramid_levels &&
         std::min(bank_size_.width, bank_size_.height) / static_cast<double>(2 << j) >= params.pyramid_min_template_px)
    ++j;
  const std::vector<cv::Mat>& bank = j == 0 ? bank_ : bank_pyramid_[static_cast<std::size_t>(j - 1)];
  // Coarse frame: where the target (current scale) appears at the bank's level-j size.
  const double k = k_frame_per_model(scale_) * static_cast<double>(1 << j);
  const int L = level_for(k);
  const cv::Mat& src = level(L);
  const double g = std::min(1.0, static_cast<double>(1 << L) / k);  // coarse px per level-L px
  const cv::Size csize(std::max(1, static_cast<int>(std::lround(src.cols * g))),
                       std::max(1, static_cast<int>(std::lround(src.rows * g))));
  const cv::Size tsize = bank.front().size();
  if (csize.width < tsize.width || csize.height < tsize.height) return {};
  cv::Mat coarse = view(coarse_frame_buf_, csize, CV_8UC1);
  cv::resize(src, coarse, csize, 0, 0, cv::INTER_AREA);
  const double gx = static_cast<double>(csize.width) / src.cols;
  const double gy = static_cast<double>(csize.height) / src.rows;

  Candidates found{};
  int n_found = 0;
  const int n = static_cast<int>(bank.size());
  const cv::Size rsize(csize.width - tsize.width + 1, csize.height - tsize.height + 1);
  const double min_dist2 = 0.25 * (tsize.width * tsize.width + tsize.height * tsize.height);
  // One coarse frame, n templates: its spectrum and integral images once, each copy's spectrum once per
  // bank and frame size (a LOST target is searched for frame after frame), unless that cache would be
  // large: then one slot, each copy's spectrum again every frame.
  const bool cached = BlockZncc::spectra_bytes(csize, 1, n) <= kMaxCoarseSpectraBytes;
  coarse_bank_.configure(csize, tsize, 1, cached ? n : 1);
  if (cached) {
    for (int i = 0; i < n; ++i) coarse_bank_.set_template(i, bank[static_cast<std::size_t>(i)], bank_version_);
  }
  coarse_bank_.set_window(coarse);
  // A small target (or a scale gone small) makes the coarse frame large: past kMaxCoarseWork the copies
  // are spread over `slices` frames, so that no frame of the gimbal loop waits seconds for this search.
  const double work = static_cast<double>(rsize.area()) * n;
  const int slices = std::clamp(static_cast<int>(std::ceil(work / kMaxCoarseWork)), 1, n);
  const int slice = slices > 1 ? static_cast<int>(coarse_slice_++ % static_cast<std::uint64_t>(slices)) : 0;
  for (int i = slice; i < n; i += slices) {
    cv::Mat result = view(coarse_result_buf_, rsize, CV_32FC1);
    if (cached) {
      coarse_bank_.map(i, result);
    } else {
      // A distinct version per copy: slot 0 holds whichever copy came last.
      coarse_bank_.set_template(0, bank[static_cast<std::size_t>(i)], bank_version_ * 4096 + static_cast<std::uint64_t>(i) + 1);
      coarse_bank_.map(0, result);
    }
    const Peak peak = find_peak(result, false, false);
    const Candidate c{peak.score, peak.location + cv::Point2d(0.5 * tsize.width, 0.5 * tsize.height), 360.0 * i / n};
    keep_candidate(found, n_found, c, min_dist2);
  }
  std::sort(found.begin(), found.begin() + n_found, [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  Detection best;
  best.score = -2.0;
  const double step = 360.0 / n;
  const int refine = std::min(n_found, params.redetect_candidates);
  for (int f = 0; f < refine; ++f) {
    const Candidate& c = found[static_cast<std::size_t>(f)];
    const cv::Point2d at_frame = up_levels({c.at.x / gx, c.at.y / gy}, L);
    const Detection d = search_window_warp(at_frame, static_cast<double>(1 << j) + 2.0, c.angle_deg, 0.5 * step,
                                           std::max(0.5 * step, 1.0));
    if (refined != nullptr) refined->push_back(d);
    if (d.score > best.score) best = d;
  }
  best.found = best.score > -2.0 && accept(best, params.redetect_ratio);
  return best;
}

bool TrackerImpl::accept(const Detection& d, double ratio) const {
  if (!std::isfinite(d.score) || d.score < params.match_threshold) return false;
  if (params.relative_decision && !history_.empty() && d.score < ratio * history_.median()) return false;
  if (params.min_peak_sharpness > 0.0 && d.sharpness < params.min_peak_sharpness) return false;
  return true;
}

bool TrackerImpl::accept_weak(const Detection& d) const {
  if (params.consistent_ratio <= 0.0 || history_.empty() || weak_run_ >= params.consistent_max_run) return false;
  if (!std::isfinite(d.score) || d.score < params.match_threshold || d.score < params.consistent_ratio * history_.median())
    return false;
  if (params.min_peak_sharpness > 0.0 && d.sharpness < params.min_peak_sharpness) return false;
  return kf_.mahalanobis2({d.centre.x, d.centre.y}) <= params.consistent_chi2;
}

void TrackerImpl::maybe_update_template(const Detection& d) {
  if (params.template_update_rate <= 0.0) return;
  if (!history_.empty() && d.score < params.template_update_min_ratio * history_.median()) return;
  cv::Mat patch = view(patch_buf_, model_size_, CV_8UC1);
  sample_at(d.centre, d.angle_deg, k_frame_per_model(d.scale), model_size_, patch);
  cv::accumulateWeighted(patch, templ_acc_, params.template_update_rate);
  cv::Mat candidate = view(candidate_buf_, model_size_, CV_8UC1);
  templ_acc_.convertTo(candidate, CV_8U);
  if (zncc_same_size(candidate, anchor_) < params.anchor_min_zncc || stddev(candidate) < 1e-3) {
    templ_.convertTo(templ_acc_, CV_32F);  // refused: it would drift off the original
    return;
  }
  candidate.copyTo(templ_);
  ++templ_version_;
}

}  // namespace skytrack::tracking::detail
