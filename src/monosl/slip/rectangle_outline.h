#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "monosl/core/camera.h"
#include "monosl/core/edge_points.h"

namespace monosl::slip {

// A dark rectangle's outline as the thesis's three visible edges (Fig. 4-4):
// v[0] → v[1] a side (from where it leaves the view, or the far vertex, to
// the corner), v[1] → v[2] the end edge, v[2] → v[3] the other side. Under
// perspective the sides need not be parallel, and the hidden edge may lie
// beyond any image border.
struct Outline {
  std::array<Eigen::Vector2d, 4> v;  // image pixels
  bool whole = false;                // all four edges in view
  // Grey-level step across the end edge and the two sides (light side − dark
  // side, a few pixels either side, median along the edge).
  std::array<double, 3> contrast{0, 0, 0};
  double score = 0;  // the weakest edge's step: how clearly this is a rectangle's outline
};

struct OutlineSearch {
  double min_area_fraction = 0.01;  // smaller dark regions are not the rectangle
  int laser_band_px = 7;            // half-height of the band about the laser line closed over
  bool across = true;               // the laser line runs across the image (else down it)
};

// The outlines of dark rectangles in a smoothed grey image (CV_32F) that the
// laser line crosses on both sides, best first and not yet aligned, from one search pass (0 …
// OutlinePasses() − 1, cheapest first; later passes look at other scales and
// smoothings, for a faint label on a coarse grain). The image is thresholded
// at a ladder of grey levels, so a faint label on a grainy face, or a dark
// label beside a darker background, still stands out at one of them.
// `uncrossed` is set when a rectangle was found that the laser misses.
std::vector<Outline> FindRectangleOutlines(const cv::Mat& smooth, const ImageLine& laser, const PinholeCamera& camera,
                                           const OutlineSearch& search, int pass, bool* uncrossed);
int OutlinePasses();

// Moves each of the outline's edges to the line nearby across which the image
// steps the most (a region's outline follows grain and noise; the step
// integrated along a line does not), and measures its steps again.
void AlignOutline(const cv::Mat& smooth, Outline* outline);

// The share of the edge a → b (its middle 80 %, in ten parts, each part's
// step averaged along it) across which the image steps by at least `level`
// grey levels, light side away from `inside`.
double StepCoverage(const cv::Mat& smooth, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& inside,
                    double level);

}  // namespace monosl::slip
