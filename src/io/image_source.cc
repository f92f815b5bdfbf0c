#include "io/image_source.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "io/live_source.h"

namespace vdock {

namespace {

class SingleImageSource : public ImageSource {
 public:
  explicit SingleImageSource(std::string path) : path_(std::move(path)) {}
  bool next(SourceFrame* f) override {
    if (done_) return false;
    done_ = true;
    f->bgr = readImageBgr(path_);
    f->missing = false;
    f->index = 0;
    f->name = path_;
    return true;
  }
  std::string describe() const override { return path_; }
  int frameCount() const override { return 1; }

 private:
  std::string path_;
  bool done_ = false;
};

// An image sequence given by a printf pattern; the indices present are found on disk
// at open time, so gaps are known and reported as missing frames.
class SequenceSource : public ImageSource {
 public:
  SequenceSource(std::string pattern, const std::string& option) : pattern_(std::move(pattern)) {
    namespace fs = std::filesystem;
    const fs::path p(pattern_);
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (!fs::is_directory(dir))
      throw InputError(option, "", "directory of sequence '" + pattern_ + "' does not exist");
    // Turn the file-name pattern into a regex: %d / %0Nd become a captured number.
    const std::string name = p.filename().string();
    std::string rx;
    bool have_number = false;
    for (size_t i = 0; i < name.size(); ++i) {
      if (name[i] == '%') {
        size_t j = i + 1;
        while (j < name.size() && isdigit(static_cast<unsigned char>(name[j]))) ++j;
        if (j < name.size() && name[j] == 'd' && !have_number) {
          rx += "([0-9]+)";
          have_number = true;
          i = j;
          continue;
        }
        throw InputError(
            option, "",
            "sequence pattern '" + pattern_ + "' must contain one %d or %0Nd and no other %");
      }
      if (std::string(".[]{}()*+?^$|\\").find(name[i]) != std::string::npos) rx += '\\';
      rx += name[i];
    }
    const std::regex re(rx);
    for (const auto& entry : fs::directory_iterator(dir)) {
      std::smatch m;
      const std::string fn = entry.path().filename().string();
      if (std::regex_match(fn, m, re)) indices_[std::stoi(m[1].str())] = entry.path().string();
    }
    if (indices_.empty())
      throw InputError(option, "", "no file matches sequence pattern '" + pattern_ + "'");
    first_ = indices_.begin()->first;
    last_ = indices_.rbegin()->first;
    current_ = first_;
  }
  bool next(SourceFrame* f) override {
    if (current_ > last_) return false;
    f->index = current_;
    const auto it = indices_.find(current_);
    ++current_;
    if (it == indices_.end()) {
      char buf[1024];
      std::snprintf(buf, sizeof buf, pattern_.c_str(), f->index);
      f->name = buf;
      f->missing = true;
      f->bgr.release();
      return true;
    }
    f->name = it->second;
    f->missing = false;
    f->bgr = readImageBgr(it->second);
    return true;
  }
  std::string describe() const override { return pattern_; }
  int frameCount() const override { return last_ - first_ + 1; }
  int firstIndex() const { return first_; }

 private:
  std::string pattern_;
  std::map<int, std::string> indices_;
  int first_ = 0, last_ = -1, current_ = 0;
};

// A video file, read frame by frame.
class VideoFileSource : public ImageSource {
 public:
  VideoFileSource(const std::string& spec, const std::string& option) : spec_(spec) {
    cap_.open(spec);
    if (!cap_.isOpened()) throw InputError(option, "", "cannot open video '" + spec + "'");
    count_ = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_COUNT));
  }
  bool next(SourceFrame* f) override {
    cv::Mat img;
    if (!cap_.read(img) || img.empty()) return false;  // the end of the video
    f->index = index_++;
    f->name = spec_ + " frame " + std::to_string(f->index);
    f->bgr = toBgr8(img);
    f->missing = f->bgr.empty();
    f->missing_reason = f->missing ? "unsupported pixel format" : "";
    return true;
  }
  std::string describe() const override { return spec_; }
  int frameCount() const override { return count_ > 0 ? count_ : -1; }

 private:
  std::string spec_;
  cv::VideoCapture cap_;
  int index_ = 0, count_ = -1;
};

}  // namespace

cv::Mat toBgr8(const cv::Mat& img) {
  cv::Mat out = img;
  if (out.depth() == CV_16U)
    out.convertTo(out, CV_8U, 1.0 / 257.0);
  else if (out.depth() != CV_8U)
    return {};
  if (out.channels() == 1)
    cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  else if (out.channels() == 4)
    cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
  else if (out.channels() != 3)
    return {};
  return out;
}

cv::Mat readImageBgr(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "image file not found");
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("cannot decode image: ") + e.err);
  }
  if (img.empty()) throw InputError(path, "", "cannot decode image (unsupported or corrupt file)");
  cv::Mat bgr = toBgr8(img);
  if (bgr.empty())
    throw InputError(path, "", "unsupported image format (expected 8/16-bit grey, BGR or BGRA)");
  return bgr;
}

std::unique_ptr<ImageSource> openImageSource(const std::string& spec, const std::string& option) {
  return openImageSource(spec, option, LiveSourceOptions{});
}

std::unique_ptr<ImageSource> openImageSource(const std::string& spec, const std::string& option,
                                             const LiveSourceOptions& live) {
  if (spec.empty()) throw InputError(option, "", "empty source");
  if (isLiveSourceSpec(spec)) return openLiveSource(spec, option, live);
  if (spec.find('%') != std::string::npos) return std::make_unique<SequenceSource>(spec, option);
  if (!std::filesystem::exists(spec))
    throw InputError(spec, "", "file not found (given as " + option + ")");
  static const std::regex video(R"(.*\.(mp4|avi|mkv|mov|webm|m4v|mpg|mpeg)$)", std::regex::icase);
  if (std::regex_match(spec, video)) return std::make_unique<VideoFileSource>(spec, option);
  return std::make_unique<SingleImageSource>(spec);
}

}  // namespace vdock
