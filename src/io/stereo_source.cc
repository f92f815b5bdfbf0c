#include "io/stereo_source.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace vdock {

namespace {

void markMissing(StereoFrame* f, const std::string& reason) {
  f->missing = true;
  f->missing_reason = reason;
}

std::string sideReason(const char* side, const SourceFrame& f) {
  return std::string(side) + ": " + (f.missing_reason.empty() ? "frame missing" : f.missing_reason);
}

class TwoSourceStereo : public StereoSource {
 public:
  TwoSourceStereo(std::unique_ptr<ImageSource> left, std::unique_ptr<ImageSource> right, bool live,
                  const StereoSourceOptions& options)
      : left_(std::move(left)), right_(std::move(right)), live_(live), options_(options) {}

  bool next(StereoFrame* f) override {
    *f = StereoFrame();
    f->index = index_++;
    if (!left_->next(&f->left) || !right_->next(&f->right)) return false;
    f->dropped = f->left.dropped_before + f->right.dropped_before;
    if (f->left.missing || f->right.missing) {
      markMissing(f, f->left.missing ? sideReason("left", f->left) : sideReason("right", f->right));
      return true;
    }
    if (!live_) return true;
    f->skew_s = f->left.time_s - f->right.time_s;
    if (std::abs(f->skew_s) > options_.max_skew_s) {
      // The older frame's successor may be closer to the newer one.
      const bool left_older = f->skew_s < 0;
      SourceFrame& older = left_older ? f->left : f->right;
      if (!(left_older ? left_ : right_)->next(&older)) return false;
      f->dropped += older.dropped_before;
      if (older.missing) {
        markMissing(f, sideReason(left_older ? "left" : "right", older));
        return true;
      }
      f->skew_s = f->left.time_s - f->right.time_s;
    }
    if (std::abs(f->skew_s) > options_.max_skew_s) {
      char why[128];
      std::snprintf(why, sizeof why, "left/right frames %.1f ms apart > %.1f ms",
                    1000 * std::abs(f->skew_s), 1000 * options_.max_skew_s);
      markMissing(f, why);
    }
    return true;
  }

  std::string describe() const override { return left_->describe() + " + " + right_->describe(); }
  int frameCount() const override {
    const int l = left_->frameCount(), r = right_->frameCount();
    return l < 0 || r < 0 ? -1 : std::min(l, r);
  }

 private:
  std::unique_ptr<ImageSource> left_, right_;
  bool live_;
  StereoSourceOptions options_;
  int index_ = 0;
};

class SideBySideStereo : public StereoSource {
 public:
  SideBySideStereo(std::unique_ptr<ImageSource> source, std::string option)
      : source_(std::move(source)), option_(std::move(option)) {}

  bool next(StereoFrame* f) override {
    *f = StereoFrame();
    f->index = index_++;
    SourceFrame whole;
    if (!source_->next(&whole)) return false;
    f->dropped = whole.dropped_before;
    for (SourceFrame* side : {&f->left, &f->right}) {
      *side = whole;
      side->bgr = cv::Mat();
    }
    f->left.name = whole.name + " (left half)";
    f->right.name = whole.name + " (right half)";
    if (whole.missing) {
      markMissing(f, whole.missing_reason.empty() ? "frame missing" : whole.missing_reason);
      return true;
    }
    if (whole.bgr.cols % 2 != 0)
      throw InputError(option_, "",
                       whole.name + " is " + std::to_string(whole.bgr.cols) +
                           " pixels wide: a side-by-side frame needs an even width");
    const int half = whole.bgr.cols / 2;
    f->left.bgr = whole.bgr(cv::Rect(0, 0, half, whole.bgr.rows)).clone();
    f->right.bgr = whole.bgr(cv::Rect(half, 0, half, whole.bgr.rows)).clone();
    f->skew_s = std::isfinite(whole.time_s) ? 0.0 : whole.time_s;
    return true;
  }

  std::string describe() const override { return "side by side " + source_->describe(); }
  int frameCount() const override { return source_->frameCount(); }

 private:
  std::unique_ptr<ImageSource> source_;
  std::string option_;
  int index_ = 0;
};

}  // namespace

std::string StereoSourceOptions::validate() const {
  if (!(max_skew_s > 0 && max_skew_s <= 10)) return "max_skew_s: expected a skew in (0, 10] s";
  return live.validate();
}

std::unique_ptr<StereoSource> openStereoSource(const std::string& left, const std::string& right,
                                               const StereoSourceOptions& options,
                                               const std::string& left_option,
                                               const std::string& right_option) {
  throwIfInvalid(options.validate(), left_option);
  const bool live_l = isLiveSourceSpec(left), live_r = isLiveSourceSpec(right);
  if (live_l != live_r)
    throw InputError(right_option, "",
                     "one side is live (camera:N or gst:...) and the other is not: frames "
                     "cannot be paired by time or by index");
  auto l = openImageSource(left, left_option, options.live);
  auto r = openImageSource(right, right_option, options.live);
  return pairStereoSources(std::move(l), std::move(r), live_l, options);
}

std::unique_ptr<StereoSource> pairStereoSources(std::unique_ptr<ImageSource> left,
                                                std::unique_ptr<ImageSource> right, bool by_time,
                                                const StereoSourceOptions& options) {
  throwIfInvalid(options.validate(), "stereo source");
  return std::make_unique<TwoSourceStereo>(std::move(left), std::move(right), by_time, options);
}

std::unique_ptr<StereoSource> openSideBySideSource(const std::string& spec,
                                                   const StereoSourceOptions& options,
                                                   const std::string& option) {
  throwIfInvalid(options.validate(), option);
  return std::make_unique<SideBySideStereo>(openImageSource(spec, option, options.live), option);
}

}  // namespace vdock
