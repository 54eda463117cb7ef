#pragma once

#include <opencv2/core.hpp>

namespace monosl::stripe {

// How far each pixel of the laser signal stands above both of its neighbours
// `reach` rows away (across the stripes, which run along the rows of the
// work image): max(0, v(y) − max(v(y − reach), v(y + reach))). A thin bright
// line keeps its height; a plateau, a slope, the bright side of a step (a
// chessboard's square, a panel edge in room light) and a blob much wider than
// `reach` (a stray light, a lamp, a lit wall) give about nothing, so neither
// can set a threshold nor hold a region. With `along` > 1 the signal is first
// averaged over that many columns along the stripes, which lowers the noise
// by √along without blurring the profile across them (faint stripes). Same
// type as the signal; rows within `reach` of the top or bottom are 0.
cv::Mat LineContrast(const cv::Mat& signal, int reach, int along);

// The reach for stripes whose profile has Gaussian σ `sigma_px`: far enough
// out that the profile is gone, so the line keeps nearly all its height.
int LineContrastReach(double sigma_px);

// A first guess of the stripes' profile σ from the signal itself (work
// pixels), before any stripe is found: the second moment about the brightest
// pixel of sampled columns, taken from the thinner structures (a glow or a
// lit patch is wide, a laser line thin).
double GuessStripeSigma(const cv::Mat& signal);

}  // namespace monosl::stripe
