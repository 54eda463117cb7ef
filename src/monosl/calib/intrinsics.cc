#include "monosl/calib/intrinsics.h"

#include <opencv2/calib3d.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "monosl/core/enum_names.h"
#include "monosl/core/error.h"
#include "monosl/core/geometry.h"
#include "monosl/core/option_check.h"
#include "monosl/core/statistics.h"
#include "monosl/core/units.h"

namespace monosl::calib {
namespace {

constexpr std::initializer_list<EnumName<FixK3>> kFixK3Names = {{FixK3::kAuto, "auto"}, {FixK3::kYes, "yes"}, {FixK3::kNo, "no"}};

constexpr int kCoverageGrid = 10;
constexpr double kCornerRegion = 0.25;  // the image's corner regions: this share of width and height
constexpr double kMinTiltRangeDeg = 20.0;

struct Calibration {
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
};

Calibration Calibrate(const std::vector<std::vector<cv::Point3f>>& object, const std::vector<std::vector<cv::Point2f>>& image,
                      cv::Size size, int flags) {
  Calibration c;
  c.rms = cv::calibrateCamera(object, image, size, c.k, c.d, c.rvecs, c.tvecs, flags,
                              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, DBL_EPSILON));
  return c;
}

double ViewRms(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image, const Calibration& c, size_t view) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, c.rvecs[view], c.tvecs[view], c.k, c.d, projected);
  double sum2 = 0;
  for (size_t i = 0; i < image.size(); ++i) sum2 += std::pow(cv::norm(image[i] - projected[i]), 2);
  return std::sqrt(sum2 / image.size());
}

}  // namespace

const char* ToString(FixK3 fix) { return NameOf(kFixK3Names, fix); }
FixK3 FixK3FromString(const std::string& name) { return ValueNamed(kFixK3Names, "fix k3", name); }

void IntrinsicsOptions::Check() const {
  target.Check();
  const OptionCheck check("intrinsics options");
  check.Rule(max_view_rms_px > 0, "max_view_rms_px", max_view_rms_px, "positive");
  check.Range("min_views", min_views, 2, 1e6);
}

namespace {

// The index of a view in `found` whose points lie where these do (within
// a tenth of a pixel each): the same image given twice; −1 for none.
int SameViewAs(const std::vector<std::vector<cv::Point2f>>& found, const std::vector<cv::Point2f>& points) {
  for (size_t v = 0; v < found.size(); ++v) {
    if (found[v].size() != points.size()) continue;
    double worst = 0;
    for (size_t i = 0; i < points.size(); ++i) worst = std::max(worst, static_cast<double>(cv::norm(found[v][i] - points[i])));
    if (worst < 0.1) return static_cast<int>(v);
  }
  return -1;
}

// Finds the target in every view; repeated views are reported, not used. A view of another image
// size, or views that mostly show a larger board than the target given, are an error.
// Returns the points of the views found, with each one's index in `views` in `view_of`.
std::vector<std::vector<cv::Point2f>> DetectViews(const std::vector<cv::Mat>& images, const std::vector<std::string>& names,
                                                  const IntrinsicsOptions& options, std::vector<ViewReport>* views,
                                                  std::vector<size_t>* view_of) {
  const CalibrationTarget& target = options.target;
  std::vector<std::vector<cv::Point2f>> found;
  const cv::Size size = images.front().size();
  int shown_views = 0, larger_views = 0;  // views showing a board; of them, a larger one than the target
  std::string larger_reason;
  for (size_t k = 0; k < images.size(); ++k) {
    ViewReport view;
    view.name = k < names.size() ? names[k] : "view " + std::to_string(k);
    if (images[k].size() != size) {
      // Intrinsics hold for one image size: a view of another is another camera, or another mode of it.
      throw Error(view.name + ": " + std::to_string(images[k].cols) + "×" + std::to_string(images[k].rows) + " pixels, where " +
                  (names.empty() ? "the first view" : names.front()) + " has " + std::to_string(size.width) + "×" +
                  std::to_string(size.height) + ": give views of one camera at one resolution");
    } else {
      const auto start = std::chrono::steady_clock::now();
      const TargetDetection d = DetectTarget(images[k], target);
      view.search_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (d.larger_target_in_view) {
        ++larger_views;
        if (larger_reason.empty()) larger_reason = view.name + ": " + d.reason;
      }
      shown_views += d.found || d.larger_target_in_view;
      view.detector = d.detector;
      const int repeated = d.found ? SameViewAs(found, d.points) : -1;
      if (repeated >= 0) {
        view.reason = "the same view as " + (*views)[(*view_of)[repeated]].name + ": a repeated view adds no information";
      } else if (d.found) {
        found.push_back(d.points);
        view_of->push_back(views->size());
        view.used = true;
      } else {
        view.reason = d.reason;
      }
    }
    views->push_back(view);
    if (options.on_view) options.on_view(k, images.size(), view);
  }
  // Most boards seen larger than the target: the target's size was given wrong
  // (one view may count a border row; a search may also stop at the pattern).
  if (shown_views > 0 && 2 * larger_views > shown_views) throw Error(larger_reason);
  return found;
}

// How much of the image the points cover, and whether they reach all four corners.
void MeasureCoverage(const std::vector<std::vector<cv::Point2f>>& found, const cv::Size& size, IntrinsicsResult* result) {
  std::vector<char> cells(kCoverageGrid * kCoverageGrid, 0);
  bool corner_region[4] = {false, false, false, false};
  for (const auto& corners : found) {
    for (const cv::Point2f& p : corners) {
      const int i = std::clamp(static_cast<int>(p.x / size.width * kCoverageGrid), 0, kCoverageGrid - 1);
      const int j = std::clamp(static_cast<int>(p.y / size.height * kCoverageGrid), 0, kCoverageGrid - 1);
      cells[j * kCoverageGrid + i] = 1;
      const bool left = p.x < kCornerRegion * size.width, right = p.x > (1 - kCornerRegion) * size.width;
      const bool top = p.y < kCornerRegion * size.height, bottom = p.y > (1 - kCornerRegion) * size.height;
      if (top && left) corner_region[0] = true;
      if (top && right) corner_region[1] = true;
      if (bottom && left) corner_region[2] = true;
      if (bottom && right) corner_region[3] = true;
    }
  }
  result->coverage = std::accumulate(cells.begin(), cells.end(), 0) / double(cells.size());
  result->reaches_corners = corner_region[0] && corner_region[1] && corner_region[2] && corner_region[3];
}

// Calibrates, then rejects the views whose error stands out (blurred, moved
// during exposure, a wrong detection) once and calibrates again without them.
Calibration CalibrateRejectingOutliers(const std::vector<cv::Point3f>& board, const std::vector<std::vector<cv::Point2f>>& found,
                                       const std::vector<size_t>& view_of, const cv::Size& size, int flags,
                                       const IntrinsicsOptions& options, IntrinsicsResult* result) {
  std::vector<std::vector<cv::Point3f>> object(found.size(), board);
  Calibration c = Calibrate(object, found, size, flags);
  std::vector<double> errors;
  for (size_t v = 0; v < found.size(); ++v) errors.push_back(ViewRms(board, found[v], c, v));
  const double median = Median(errors);
  const double limit = std::max(options.max_view_rms_px, 3.0 * median);
  std::vector<std::vector<cv::Point2f>> kept;
  std::vector<size_t> kept_view;
  for (size_t v = 0; v < found.size(); ++v) {
    if (errors[v] > limit) {
      ViewReport& report = result->views[view_of[v]];
      report.used = false;
      report.rms_px = errors[v];
      char text[160];
      std::snprintf(text, sizeof text, "reprojection error %.2f px against a median of %.2f px: blurred, moved, or a wrong detection",
                    errors[v], median);
      report.reason = text;
    } else {
      kept.push_back(found[v]);
      kept_view.push_back(view_of[v]);
    }
  }
  if (kept.size() != found.size()) {
    if (static_cast<int>(kept.size()) < options.min_views) throw Error("intrinsics: too few consistent views remain after rejecting outliers");
    object.assign(kept.size(), board);
    c = Calibrate(object, kept, size, flags);
  }
  for (size_t v = 0; v < kept.size(); ++v) result->views[kept_view[v]].rms_px = ViewRms(board, kept[v], c, v);
  return c;
}

// The largest angle between two views' board normals.
double TiltRangeDeg(const Calibration& c) {
  std::vector<Eigen::Vector3d> normals;
  for (const cv::Mat& r : c.rvecs) {
    cv::Mat rotation;
    cv::Rodrigues(r, rotation);
    normals.emplace_back(rotation.at<double>(0, 2), rotation.at<double>(1, 2), rotation.at<double>(2, 2));
  }
  double range = 0;
  for (size_t a = 0; a < normals.size(); ++a)
    for (size_t b = a + 1; b < normals.size(); ++b) range = std::max(range, AngleBetween(normals[a], normals[b]) * kDegPerRad);
  return range;
}

void AddWarnings(IntrinsicsResult* result) {
  char text[256];
  if (!result->reaches_corners) {
    result->warnings.push_back(std::string("the corners never reach all four corners of the image: distortion there is extrapolated") +
                               (result->k3_fixed ? "; k3 was fixed at 0" : ""));
  }
  if (result->tilt_range_deg < kMinTiltRangeDeg) {
    std::snprintf(text, sizeof text, "the board's tilt varies by only %.0f° between views: tilt it more (%.0f° or more) so the focal length is well determined",
                  result->tilt_range_deg, kMinTiltRangeDeg);
    result->warnings.push_back(text);
  }
  if (result->coverage < 0.5) {
    std::snprintf(text, sizeof text, "the corners cover only %.0f%% of the image: move the board over the whole field", 100.0 * result->coverage);
    result->warnings.push_back(text);
  }
}

}  // namespace

IntrinsicsResult CalibrateIntrinsics(const std::vector<cv::Mat>& images, const std::vector<std::string>& names,
                                     const IntrinsicsOptions& options) {
  options.Check();
  if (images.empty()) throw Error("intrinsics: no images");
  IntrinsicsResult result;
  const cv::Size size = images.front().size();
  const std::vector<cv::Point3f> board = options.target.Points();
  std::vector<size_t> view_of;  // index into result.views
  const std::vector<std::vector<cv::Point2f>> found = DetectViews(images, names, options, &result.views, &view_of);
  MeasureCoverage(found, size, &result);
  result.k3_fixed = options.fix_k3 == FixK3::kYes || (options.fix_k3 == FixK3::kAuto && !result.reaches_corners);
  const int flags = result.k3_fixed ? cv::CALIB_FIX_K3 : 0;

  if (static_cast<int>(found.size()) < options.min_views) {
    std::string why;
    for (const ViewReport& v : result.views) {
      if (!v.used) why += (why.empty() ? " " : "; ") + v.name + ": " + v.reason;
    }
    throw Error("intrinsics: only " + std::to_string(found.size()) + " of " + std::to_string(images.size()) + " views show the board, " +
                std::to_string(options.min_views) + " needed:" + why);
  }
  const Calibration c = CalibrateRejectingOutliers(board, found, view_of, size, flags, options, &result);
  result.rms_px = c.rms;
  result.tilt_range_deg = TiltRangeDeg(c);

  Eigen::Matrix3d k;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) k(r, col) = c.k.at<double>(r, col);
  std::vector<double> distortion(c.d.ptr<double>(), c.d.ptr<double>() + c.d.total());
  result.camera = PinholeCamera(size.width, size.height, k, distortion);
  AddWarnings(&result);
  return result;
}

void SaveIntrinsics(const IntrinsicsResult& result, const IntrinsicsOptions& options, const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE);
  } catch (const cv::Exception& e) {
    throw Error(path + ": cannot write (" + e.err + ")");
  }
  if (!fs.isOpened()) throw Error(path + ": cannot write the file (does its folder exist?)");
  int used = 0;
  for (const ViewReport& v : result.views) used += v.used;
  fs << "calibration_time" << "monosl calibrate intrinsics";
  fs << "nframes" << used << "image_width" << result.camera.width() << "image_height" << result.camera.height();
  fs << "board_width" << options.target.size.columns << "board_height" << options.target.size.rows << "square_size" << options.target.pitch_mm;
  fs << "flags" << (result.k3_fixed ? static_cast<int>(cv::CALIB_FIX_K3) : 0);
  fs << "camera_matrix" << result.camera.CameraMatrixMat();
  fs << "distortion_coefficients" << result.camera.DistortionMat();
  fs << "avg_reprojection_error" << result.rms_px;
  std::vector<double> errors;
  for (const ViewReport& v : result.views) {
    if (v.used) errors.push_back(v.rms_px);
  }
  fs << "per_view_reprojection_errors" << cv::Mat(errors).clone();
}

}  // namespace monosl::calib
