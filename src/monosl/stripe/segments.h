#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace monosl::stripe {

// A vertical run of pixels above the threshold in one image column, part of
// a connected bright region (blob).
struct ColumnSegment {
  int x = 0;
  int y0 = 0, y1 = 0;  // inclusive rows
  int blob = 0;
};

struct SegmentSet {
  std::vector<ColumnSegment> segments;  // sorted by column, then row
  std::vector<int> blob_area;           // pixels per blob (after the area filter, kept blobs only)
  int rejected_blobs = 0;               // regions smaller than κ (thesis eq. 5-3)
};

// Thresholds the ROI, labels 8-connected regions from row runs, drops those
// smaller than `min_area` pixels (thesis eq. 5-3) and returns the kept
// regions as column segments, ready for per-column centre estimation.
SegmentSet FindSegments(const cv::Mat& signal, const cv::Rect& roi, double threshold, double min_area);

}  // namespace monosl::stripe
