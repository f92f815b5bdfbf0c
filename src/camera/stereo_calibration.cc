#include "camera/stereo_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace vdock {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One image's board: corner pixels and their indices into CalibrationBoard::cornersMm().
struct BoardDetection {
  bool found = false;
  std::vector<cv::Point2f> uv;
  std::vector<int> ids;
};

cv::Mat toGrey(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  cv::Mat grey;
  cv::cvtColor(img, grey, img.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

BoardDetection detectChessboard(const cv::Mat& grey, const CalibrationBoard& board) {
  BoardDetection d;
  const cv::Size pattern(board.cols, board.rows);
  // The flags of OpenCV's calibration sample; FAST_CHECK turns down an image without a
  // board in milliseconds instead of seconds.
  d.found = cv::findChessboardCorners(
      grey, pattern, d.uv,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  if (!d.found) return d;
  cv::cornerSubPix(grey, d.uv, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  d.ids.resize(d.uv.size());
  for (size_t i = 0; i < d.ids.size(); ++i) d.ids[i] = static_cast<int>(i);
  return d;
}

cv::Ptr<cv::aruco::CharucoBoard> makeCharucoBoard(const CalibrationBoard& board) {
  return cv::aruco::CharucoBoard::create(
      board.cols, board.rows, static_cast<float>(board.square_mm),
      static_cast<float>(board.marker_mm),
      cv::aruco::getPredefinedDictionary(board.aruco_dictionary));
}

BoardDetection detectCharuco(const cv::Mat& grey, const CalibrationBoard& board, int min_corners) {
  BoardDetection d;
  const auto charuco = makeCharucoBoard(board);
  std::vector<std::vector<cv::Point2f>> marker_corners;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, charuco->dictionary, marker_corners, marker_ids);
  if (marker_ids.empty()) return d;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, charuco, d.uv, d.ids);
  d.found = static_cast<int>(d.uv.size()) >= min_corners;
  return d;
}

// The same physical corner order in both images: findChessboardCorners may number a
// board from either end (a 180-degree turn) independently in the two images. For a
// side-by-side rig both see the board the same way up, so the first-to-last corner
// vector must point the same way in both.
void alignChessboardOrder(const BoardDetection& left, BoardDetection* right) {
  const cv::Point2f dl = left.uv.back() - left.uv.front();
  const cv::Point2f dr = right->uv.back() - right->uv.front();
  if (dl.dot(dr) < 0) std::reverse(right->uv.begin(), right->uv.end());
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct CameraFit {
  cv::Mat K, D;
  double rms = 0;
  std::vector<double> per_view;  // per used view, px
};

CameraFit calibrateOne(const std::vector<std::vector<cv::Point3f>>& object,
                       const std::vector<std::vector<cv::Point2f>>& image, cv::Size size) {
  CameraFit f;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::Mat std_int, std_ext, per_view;
  f.rms = cv::calibrateCamera(object, image, size, f.K, f.D, rvecs, tvecs, std_int, std_ext,
                              per_view, 0);
  for (int i = 0; i < per_view.rows; ++i) f.per_view.push_back(per_view.at<double>(i));
  return f;
}

PinholeCamera toCamera(const cv::Mat& K, const cv::Mat& D, cv::Size size) {
  Eigen::Matrix3d Ke;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Ke(r, c) = K.at<double>(r, c);
  Distortion dist;
  for (int i = 0; i < std::min<int>(8, static_cast<int>(D.total())); ++i)
    dist.coeffs[i] = D.at<double>(i);
  return PinholeCamera(size.width, size.height, Ke, dist);
}

// Everything the steps share.
struct CalibrationState {
  const CalibrationBoard& board;
  const StereoCalibrationOptions& options;
  std::vector<cv::Point3f> corners_mm;
  cv::Size size_left, size_right;
  std::vector<BoardDetection> left, right;
  StereoCalibrationResult result;
};

void detectBoards(const std::vector<CalibrationImagePair>& pairs, CalibrationState* s) {
  for (const CalibrationImagePair& p : pairs) {
    const cv::Mat gl = toGrey(p.left), gr = toGrey(p.right);
    if (s->size_left.empty()) s->size_left = gl.size();
    if (s->size_right.empty()) s->size_right = gr.size();
    auto sizeText = [](cv::Size z) {
      return std::to_string(z.width) + "x" + std::to_string(z.height);
    };
    if (gl.size() != s->size_left)
      throw InputError(p.left_name, "",
                       "image is " + sizeText(gl.size()) + " but the first left image is " +
                           sizeText(s->size_left));
    if (gr.size() != s->size_right)
      throw InputError(p.right_name, "",
                       "image is " + sizeText(gr.size()) + " but the first right image is " +
                           sizeText(s->size_right));
    CalibrationViewResult v;
    v.left_name = p.left_name;
    v.right_name = p.right_name;
    v.rms_left_px = v.rms_right_px = kNaN;
    const bool charuco = s->board.kind == CalibrationBoard::Kind::kCharuco;
    BoardDetection dl = charuco ? detectCharuco(gl, s->board, s->options.min_charuco_corners)
                                : detectChessboard(gl, s->board);
    BoardDetection dr = charuco ? detectCharuco(gr, s->board, s->options.min_charuco_corners)
                                : detectChessboard(gr, s->board);
    if (!charuco && dl.found && dr.found) alignChessboardOrder(dl, &dr);
    v.corners_left = static_cast<int>(dl.uv.size());
    v.corners_right = static_cast<int>(dr.uv.size());
    if (!dl.found || !dr.found) {
      v.rejected = !dl.found && !dr.found ? "board not found in either image"
                   : !dl.found            ? "board not found in the left image"
                                          : "board not found in the right image";
    } else {
      v.uv_left = dl.uv;
      v.uv_right = dr.uv;
      v.sharpness_left = boardSharpness(gl, dl.uv);
      v.sharpness_right = boardSharpness(gr, dr.uv);
    }
    s->result.views.push_back(v);
    s->left.push_back(std::move(dl));
    s->right.push_back(std::move(dr));
  }
}

// Step 2's blur test, once every board is found: absolute, and relative to the set's median.
void rejectBlurred(CalibrationState* s) {
  std::vector<double> sharpness;
  for (const auto& v : s->result.views)
    if (v.rejected.empty()) sharpness.push_back(std::min(v.sharpness_left, v.sharpness_right));
  const double limit =
      std::max(s->options.min_sharpness, s->options.min_relative_sharpness * median(sharpness));
  for (auto& v : s->result.views) {
    const double sharp = std::min(v.sharpness_left, v.sharpness_right);
    if (!v.rejected.empty() || sharp >= limit) continue;
    std::ostringstream why;
    why << "blur: variance of Laplacian " << std::lround(sharp) << " in the "
        << (v.sharpness_left < v.sharpness_right ? "left" : "right") << " image < "
        << std::lround(limit) << " (max of " << s->options.min_sharpness << " and "
        << s->options.min_relative_sharpness << " x the views' median)";
    v.rejected = why.str();
  }
}

std::vector<int> usedViews(const CalibrationState& s) {
  std::vector<int> used;
  for (size_t i = 0; i < s.result.views.size(); ++i)
    if (s.result.views[i].rejected.empty()) used.push_back(static_cast<int>(i));
  return used;
}

void requireViews(const CalibrationState& s, const std::vector<int>& used) {
  if (static_cast<int>(used.size()) >= s.options.min_views) return;
  std::ostringstream why;
  why << used.size() << " usable view(s) of " << s.result.views.size() << ", need at least "
      << s.options.min_views;
  for (const auto& v : s.result.views)
    if (!v.rejected.empty()) {
      why << "; " << v.left_name << ": " << v.rejected;
      break;
    }
  throw InputError("calibration", "", why.str());
}

void cameraPoints(const CalibrationState& s, const std::vector<BoardDetection>& d,
                  const std::vector<int>& used, std::vector<std::vector<cv::Point3f>>* object,
                  std::vector<std::vector<cv::Point2f>>* image) {
  object->clear();
  image->clear();
  for (int i : used) {
    std::vector<cv::Point3f> o;
    for (int id : d[i].ids) o.push_back(s.corners_mm[id]);
    object->push_back(o);
    image->push_back(d[i].uv);
  }
}

// Step 3: each camera alone, outliers out, each camera again.
void calibrateCameras(CalibrationState* s, CameraFit* left, CameraFit* right) {
  std::vector<std::vector<cv::Point3f>> ol, orr;
  std::vector<std::vector<cv::Point2f>> il, ir;
  for (int round = 0; round < 2; ++round) {
    const std::vector<int> used = usedViews(*s);
    requireViews(*s, used);
    cameraPoints(*s, s->left, used, &ol, &il);
    cameraPoints(*s, s->right, used, &orr, &ir);
    *left = calibrateOne(ol, il, s->size_left);
    *right = calibrateOne(orr, ir, s->size_right);
    if (round == 1) break;
    const double lim_l =
        std::max(s->options.outlier_factor * median(left->per_view), s->options.outlier_floor_px);
    const double lim_r =
        std::max(s->options.outlier_factor * median(right->per_view), s->options.outlier_floor_px);
    bool any = false;
    for (size_t k = 0; k < used.size(); ++k) {
      const bool out_l = left->per_view[k] > lim_l, out_r = right->per_view[k] > lim_r;
      if (!out_l && !out_r) continue;
      std::ostringstream why;
      why.precision(3);
      why << "outlier: per-view RMS " << (out_l ? left->per_view[k] : right->per_view[k])
          << " px in the " << (out_l ? "left" : "right") << " camera > "
          << s->options.outlier_factor << " x median and > " << s->options.outlier_floor_px
          << " px";
      s->result.views[used[k]].rejected = why.str();
      any = true;
    }
    if (!any) break;
  }
}

// Object points and both images' pixels of the corners seen in both images.
void commonPoints(const CalibrationState& s, const std::vector<int>& used,
                  std::vector<std::vector<cv::Point3f>>* object,
                  std::vector<std::vector<cv::Point2f>>* uv_left,
                  std::vector<std::vector<cv::Point2f>>* uv_right) {
  for (int i : used) {
    std::map<int, cv::Point2f> right_by_id;
    for (size_t k = 0; k < s.right[i].ids.size(); ++k)
      right_by_id[s.right[i].ids[k]] = s.right[i].uv[k];
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> l, r;
    for (size_t k = 0; k < s.left[i].ids.size(); ++k) {
      const auto it = right_by_id.find(s.left[i].ids[k]);
      if (it == right_by_id.end()) continue;
      o.push_back(s.corners_mm[s.left[i].ids[k]]);
      l.push_back(s.left[i].uv[k]);
      r.push_back(it->second);
    }
    object->push_back(o);
    uv_left->push_back(l);
    uv_right->push_back(r);
  }
}

// Step 4: extrinsics with fixed intrinsics, then the optional joint refinement.
void calibrateExtrinsics(CalibrationState* s, const CameraFit& left, const CameraFit& right) {
  const std::vector<int> used = usedViews(*s);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> uv_l, uv_r;
  commonPoints(*s, used, &object, &uv_l, &uv_r);
  for (size_t k = 0; k < used.size(); ++k) {
    s->result.views[used[k]].corners_common = static_cast<int>(object[k].size());
    if (object[k].size() < 4)
      throw InputError(s->result.views[used[k]].left_name, "",
                       "fewer than 4 board corners seen in both images of this pair");
  }
  cv::Mat K1 = left.K.clone(), D1 = left.D.clone(), K2 = right.K.clone(), D2 = right.D.clone();
  cv::Mat R, T, E, F, per_view;
  StereoCalibrationResult& r = s->result;
  r.rms_stereo_fixed_px = cv::stereoCalibrate(object, uv_l, uv_r, K1, D1, K2, D2, s->size_left, R,
                                              T, E, F, per_view, cv::CALIB_FIX_INTRINSIC);
  r.rms_stereo_px = r.rms_stereo_fixed_px;
  if (s->options.joint_refinement) {
    cv::Mat jK1 = K1.clone(), jD1 = D1.clone(), jK2 = K2.clone(), jD2 = D2.clone();
    cv::Mat jR = R.clone(), jT = T.clone(), jE, jF, j_per_view;
    const double rms = cv::stereoCalibrate(
        object, uv_l, uv_r, jK1, jD1, jK2, jD2, s->size_left, jR, jT, jE, jF, j_per_view,
        cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_USE_EXTRINSIC_GUESS);
    if (std::isfinite(rms) && rms < r.rms_stereo_fixed_px) {
      K1 = jK1, D1 = jD1, K2 = jK2, D2 = jD2, R = jR, T = jT, per_view = j_per_view;
      r.rms_stereo_px = rms;
      r.joint_refinement_kept = true;
    }
  }
  for (size_t k = 0; k < used.size(); ++k) {
    r.views[used[k]].used = true;
    r.views[used[k]].rms_left_px = per_view.at<double>(static_cast<int>(k), 0);
    r.views[used[k]].rms_right_px = per_view.at<double>(static_cast<int>(k), 1);
  }
  r.views_used = static_cast<int>(used.size());
  r.rig.left = toCamera(K1, D1, s->size_left);
  r.rig.right = toCamera(K2, D2, s->size_right);
  Eigen::Matrix3d Re;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Re(i, j) = R.at<double>(i, j);
  r.rig.T_right_left.linear() = Re;
  r.rig.T_right_left.translation() =
      Eigen::Vector3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
}

// Step 5.
void assessCoverage(CalibrationState* s) {
  StereoCalibrationResult& r = s->result;
  std::vector<std::vector<cv::Point2f>> uv_l, uv_r;
  for (const auto& v : r.views)
    if (v.used) uv_l.push_back(v.uv_left), uv_r.push_back(v.uv_right);
  const auto& o = s->options;
  r.coverage_left = imageCoverage(uv_l, s->size_left.width, s->size_left.height, o.coverage_cols,
                                  o.coverage_rows);
  r.coverage_right = imageCoverage(uv_r, s->size_right.width, s->size_right.height, o.coverage_cols,
                                   o.coverage_rows);
  std::ostringstream w;
  w.precision(3);
  if (r.rms_stereo_px > o.warn_rms_px) {
    w << "stereo reprojection RMS " << r.rms_stereo_px << " px exceeds " << o.warn_rms_px
      << " px: check the board's flatness and square size, focus, and the rejected views";
    r.warnings.push_back(w.str());
    w.str("");
  }
  for (const auto& [name, cov] : {std::pair{"left", r.coverage_left}, {"right", r.coverage_right}})
    if (cov < o.warn_coverage) {
      w << "the " << name << " camera's corners touch " << cov * 100 << " % of a "
        << o.coverage_cols << "x" << o.coverage_rows << " grid of image cells (< "
        << o.warn_coverage * 100
        << " %): show the board near the image edges and corners too, or the distortion is "
           "extrapolated there";
      r.warnings.push_back(w.str());
      w.str("");
    }
}

}  // namespace

std::string CalibrationBoard::validate() const {
  const bool charuco = kind == Kind::kCharuco;
  const int min_size = charuco ? 3 : 2;
  if (cols < min_size || rows < min_size || cols > 100 || rows > 100)
    return std::string("board: expected ") + (charuco ? "squares" : "inner corners") +
           " per row and column in [" + std::to_string(min_size) + ", 100], got " +
           std::to_string(cols) + "x" + std::to_string(rows);
  if (!(square_mm > 0) || !std::isfinite(square_mm))
    return "square_mm: expected a square side > 0 mm";
  if (charuco) {
    if (!(marker_mm > 0 && marker_mm < square_mm))
      return "marker_mm: expected 0 < marker side < square side (mm)";
    if (aruco_dictionary < 0 || aruco_dictionary > cv::aruco::DICT_ARUCO_ORIGINAL)
      return "aruco_dictionary: not an OpenCV predefined dictionary";
    const int markers = (cols * rows) / 2;
    const int capacity = cv::aruco::getPredefinedDictionary(aruco_dictionary)->bytesList.rows;
    if (markers > capacity)
      return "aruco_dictionary: the board needs " + std::to_string(markers) +
             " markers, the dictionary has " + std::to_string(capacity);
  }
  return "";
}

std::vector<cv::Point3f> CalibrationBoard::cornersMm() const {
  if (kind == Kind::kCharuco) return makeCharucoBoard(*this)->chessboardCorners;
  std::vector<cv::Point3f> p;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      p.emplace_back(static_cast<float>(c * square_mm), static_cast<float>(r * square_mm), 0.f);
  return p;
}

std::string StereoCalibrationOptions::validate() const {
  if (!(min_sharpness >= 0)) return "min_sharpness: expected >= 0 (0 turns the blur test off)";
  if (!(min_relative_sharpness >= 0 && min_relative_sharpness < 1))
    return "min_relative_sharpness: expected in [0, 1) (0 turns the relative test off)";
  if (!(outlier_factor > 1)) return "outlier_factor: expected > 1";
  if (!(outlier_floor_px >= 0)) return "outlier_floor_px: expected >= 0 px";
  if (min_views < 3) return "min_views: expected at least 3";
  if (coverage_cols < 1 || coverage_rows < 1 || coverage_cols > 100 || coverage_rows > 100)
    return "coverage_cols: expected a grid of 1-100 cells each way";
  if (!(warn_rms_px > 0)) return "warn_rms_px: expected > 0 px";
  if (!(warn_coverage > 0 && warn_coverage <= 1)) return "warn_coverage: expected in (0, 1]";
  if (min_charuco_corners < 6) return "min_charuco_corners: expected at least 6";
  return "";
}

double boardSharpness(const cv::Mat& grey, const std::vector<cv::Point2f>& uv) {
  if (uv.size() < 3) return 0;
  std::vector<cv::Point> hull_in, hull;
  for (const auto& p : uv) hull_in.emplace_back(cvRound(p.x), cvRound(p.y));
  cv::convexHull(hull_in, hull);
  cv::Mat mask = cv::Mat::zeros(grey.size(), CV_8U);
  cv::fillConvexPoly(mask, hull, cv::Scalar(255));
  cv::Mat lap;
  cv::Laplacian(grey, lap, CV_64F, 3);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev, mask);
  return stddev[0] * stddev[0];
}

double imageCoverage(const std::vector<std::vector<cv::Point2f>>& uv, int width, int height,
                     int cols, int rows) {
  if (width <= 0 || height <= 0 || cols <= 0 || rows <= 0) return 0;
  std::vector<char> hit(static_cast<size_t>(cols) * rows, 0);
  for (const auto& view : uv)
    for (const auto& p : view) {
      const int cx = static_cast<int>(p.x * cols / width),
                cy = static_cast<int>(p.y * rows / height);
      if (cx >= 0 && cx < cols && cy >= 0 && cy < rows) hit[cy * cols + cx] = 1;
    }
  return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / hit.size();
}

bool parseBoardSize(const std::string& text, int* cols, int* rows) {
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return false;
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 3 || b.size() > 3)
    return false;
  *cols = std::stoi(a);
  *rows = std::stoi(b);
  return *cols >= 2 && *rows >= 2 && *cols <= 100 && *rows <= 100;
}

StereoCalibrationResult calibrateStereo(const std::vector<CalibrationImagePair>& pairs,
                                        const CalibrationBoard& board,
                                        const StereoCalibrationOptions& options) {
  throwIfInvalid(board.validate(), "calibration board");
  throwIfInvalid(options.validate(), "calibration options");
  CalibrationState s{board, options, board.cornersMm(), {}, {}, {}, {}, {}};
  detectBoards(pairs, &s);
  rejectBlurred(&s);
  CameraFit left, right;
  calibrateCameras(&s, &left, &right);
  s.result.rms_left_px = left.rms;
  s.result.rms_right_px = right.rms;
  calibrateExtrinsics(&s, left, right);
  assessCoverage(&s);
  return s.result;
}

}  // namespace vdock
