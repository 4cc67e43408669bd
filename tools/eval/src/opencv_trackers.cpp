// OpenCV's trackers behind EvalTracker. Each is created with its default parameters, as the OpenCV
// samples and tracker-anchors.md use them.
#include <opencv2/core.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>
#include <opencv2/video/tracking.hpp>

#include <type_traits>

#include "presets.hpp"

namespace skytrack::eval::detail {
namespace {

TrackerFailure failure(TrackerError code, std::string_view tracker, const cv::Exception& e) {
  return TrackerFailure{code, std::string{tracker} + ": " + e.what()};
}

// One OpenCV tracker. Cv is cv::Tracker (CSRT, KCF, MIL: void init(frame, Rect), bool update(frame, Rect&))
// or cv::legacy::Tracker (MOSSE lives only there in 4.6: bool init(frame, Rect2d), bool update(frame, Rect2d&));
// Box is the rectangle type its update() fills.
template <typename Cv, typename Box>
class OpenCvTracker final : public EvalTracker {
 public:
  static constexpr bool legacy = std::is_same_v<Cv, cv::legacy::Tracker>;

  OpenCvTracker(std::string name, std::function<cv::Ptr<Cv>()> create)
      : name_{std::move(name)}, create_{std::move(create)} {}

  expected<void, TrackerFailure> init(const cv::Mat& frame, const cv::Rect& box, double /*t_s*/) override {
    try {
      tracker_ = create_();
      if constexpr (legacy) {
        if (!tracker_->init(frame, cv::Rect2d{box})) {
          tracker_.reset();
          return skytrack::unexpected(TrackerFailure{TrackerError::InitFailed, name_ + ": init refused the box"});
        }
      } else {
        tracker_->init(frame, box);
      }
    } catch (const cv::Exception& e) {
      tracker_.reset();
      return skytrack::unexpected(failure(TrackerError::InitFailed, name_, e));
    }
    return {};
  }

  expected<std::optional<cv::Rect2d>, TrackerFailure> update(const cv::Mat& frame, double /*t_s*/) override {
    if (!tracker_) return skytrack::unexpected(TrackerFailure{TrackerError::UpdateFailed, name_ + ": not initialised"});
    Box box;
    try {
      if (!tracker_->update(frame, box)) return std::optional<cv::Rect2d>{};
    } catch (const cv::Exception& e) {
      return skytrack::unexpected(failure(TrackerError::UpdateFailed, name_, e));
    }
    return std::optional<cv::Rect2d>{cv::Rect2d{box}};
  }

 private:
  std::string name_;
  std::function<cv::Ptr<Cv>()> create_;
  cv::Ptr<Cv> tracker_;
};
using ModernTracker = OpenCvTracker<cv::Tracker, cv::Rect>;
using LegacyTracker = OpenCvTracker<cv::legacy::Tracker, cv::Rect2d>;

template <typename T>
TrackerSpec modern(std::string name, std::string description) {
  return TrackerSpec{name, std::move(description), [name] {
                       return std::make_unique<ModernTracker>(name, [] { return cv::Ptr<cv::Tracker>{T::create()}; });
                     }};
}

}  // namespace

std::vector<TrackerSpec> opencv_trackers() {
  std::vector<TrackerSpec> specs;
  specs.push_back(modern<cv::TrackerCSRT>("csrt", "OpenCV CSRT (discriminative correlation filter, channel/spatial reliability)"));
  specs.push_back(modern<cv::TrackerKCF>("kcf", "OpenCV KCF (kernelized correlation filter)"));
  specs.push_back(TrackerSpec{"mosse", "OpenCV legacy MOSSE (minimum output sum of squared error filter)", [] {
                                return std::make_unique<LegacyTracker>("mosse", [] {
                                  return cv::Ptr<cv::legacy::Tracker>{cv::legacy::TrackerMOSSE::create()};
                                });
                              }});
  specs.push_back(modern<cv::TrackerMIL>("mil", "OpenCV MIL (multiple instance learning)"));
  return specs;
}

}  // namespace skytrack::eval::detail
