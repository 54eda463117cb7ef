#pragma once

#include <opencv2/core.hpp>
#include <functional>
#include <string>
#include <vector>

#include "monosl/calib/calibration_target.h"
#include "monosl/core/camera.h"

namespace monosl::calib {

// Whether k3 is fixed at 0: "auto", "yes" or "no".
enum class FixK3 { kAuto, kYes, kNo };
const char* ToString(FixK3 fix);
FixK3 FixK3FromString(const std::string& name);  // throws monosl::Error("fix k3 must be auto, yes or no, got 'x'")

struct ViewReport;

struct IntrinsicsOptions {
  CalibrationTarget target;  // a chessboard or a circle grid
  // k3 is poorly determined when the corners never reach the image's
  // corners; kAuto fixes it at 0 then (and says so).
  FixK3 fix_k3 = FixK3::kAuto;
  double max_view_rms_px = 1.0;  // a view is rejected above this and above 3× the median view error
  int min_views = 3;
  // Called after each view's board search (view `index` of `count`), e.g. for a progress line.
  std::function<void(size_t index, size_t count, const ViewReport& view)> on_view;
  void Check() const;
};

struct ViewReport {
  std::string name;
  bool used = false;
  std::string detector;
  double rms_px = 0.0;
  double search_s = 0.0;  // time the board search took
  std::string reason;  // why it was not used (after the search: no board, a repeated view; after calibrating: its error)
};

struct IntrinsicsResult {
  PinholeCamera camera;
  double rms_px = 0.0;                 // over all corners of the used views
  std::vector<ViewReport> views;
  double coverage = 0.0;               // share of a 10×10 grid over the image holding a corner
  bool reaches_corners = false;        // corners in all four corner regions of the image
  double tilt_range_deg = 0.0;         // the largest angle between two views' board normals
  bool k3_fixed = false;
  std::vector<std::string> warnings;
};

// Camera calibration from views of a chessboard or a circle grid (thesis 2.2; OpenCV's calibrateCamera
// with flags 0, or CALIB_FIX_K3): views where no board is found are
// reported, views whose reprojection error stands out are rejected and the
// camera recalibrated without them. Throws monosl::Error when fewer than
// `min_views` usable views remain, naming what went wrong with each.
IntrinsicsResult CalibrateIntrinsics(const std::vector<cv::Mat>& images, const std::vector<std::string>& names,
                                     const IntrinsicsOptions& options);

// Writes camera.yaml with OpenCV's own key names and the report.
void SaveIntrinsics(const IntrinsicsResult& result, const IntrinsicsOptions& options, const std::string& path);

}  // namespace monosl::calib
