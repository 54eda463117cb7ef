#pragma once

#include <opencv2/core.hpp>

namespace monosl::stripe {

// The region of interest by the thesis's moving search window (eq. 5-1,
// 5-2): a window, started at the image centre, moves to the centroid of the
// bright pixels inside it until it stops; it then grows while bright pixels
// lie within a quarter of the image beyond its border, so it holds every line
// of the fan near the densest region and leaves out remote noise. Unlike the
// thesis, only bright structures that run some way along the stripes count:
// one bright lamp near the image centre would otherwise draw the window to
// itself and away from the stripes. Returns the full image when nothing is
// bright.
cv::Rect SelectRoi(const cv::Mat& signal, double threshold, double window_fraction);

// How many bright structures of the signal (above `level`) hold no thin
// line (no run of `line_contrast` above `line_threshold` along the
// stripes, as SelectRoi counts them): glows, lamps, lit patches. Counted
// on 16-pixel blocks, for the reason of a frame without stripes.
int CountBrightSpots(const cv::Mat& signal, double level, const cv::Mat& line_contrast, double line_threshold);

}  // namespace monosl::stripe
