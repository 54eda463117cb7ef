#pragma once

// The real photographs the composite benchmarks draw their backgrounds
// from: Debian's opencv-doc samples that are photographs (not drawings or
// renders) and hold no round object of their own (which would be a circle
// without a truth), one of each series of near-identical views.
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::bench {

inline const std::vector<std::string>& BackgroundPhotoNames() {
  static const std::vector<std::string> names = {"aero1", "aero3", "blox", "building", "ela_original", "home", "left", "left01",
                                                 "leuvenA", "leuvenB", "pca_test1", "right08", "squirrel_cls", "text_defocus", "text_motion"};
  return names;
}

// The photographs from `folder`; throws monosl::Error naming the first one missing.
inline std::vector<cv::Mat> LoadBackgroundPhotos(const std::string& folder) {
  std::vector<cv::Mat> photos;
  for (const std::string& name : BackgroundPhotoNames()) {
    const std::string path = folder + "/" + name + ".jpg";
    cv::Mat photo = cv::imread(path, cv::IMREAD_COLOR);
    if (photo.empty()) throw Error(path + ": not found (install Debian's opencv-doc, or give --photos FOLDER)");
    photos.push_back(photo);
  }
  return photos;
}

}  // namespace monosl::bench
