// Normalised mutual information between a camera image and the map rendered at a pose,
// the score of the classical baseline (Pandey et al., "Automatic extrinsic calibration of
// vision and lidar by maximizing mutual information", JFR 2015; Wolcott & Eustice, "Visual
// localization within LIDAR maps for automated urban driving", IROS 2014).
//
//   NMI(A, B) = (H(A) + H(B)) / H(A, B)   (Studholme et al., 1999), in [1, 2],
//
// with the entropies of `bins`-bin histograms over the pixels where the map has a return.
// 1 means independent, 2 means one determines the other.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "core/base/status.h"
#include "core/geometry/point_cloud.h"

namespace camloc::localize {

struct NmiOptions {
  int bins = 32;  // per channel, 2..256
  // Values of A and B mapped linearly onto the bins; values outside are clamped.
  double a_min = 0, a_max = 255;
  double b_min = 0, b_max = 1;
  // Fewer valid pixels than this give the score kNmiNoOverlap.
  int min_pixels = 64;

  Status Check() const;
};

// Below every real NMI (which is >= 1): what a pose that sees too little of the map scores.
constexpr double kNmiNoOverlap = 0.0;

// NMI of a and b (single-channel, same size, CV_8U, CV_16U or CV_32F) over the pixels where
// `mask` (CV_8U, same size, or empty: every pixel) is non-zero and both values are finite.
// `pixels` (optional) receives the number of pixels used. Throws CheckError on mismatched
// sizes or types.
double NormalizedMutualInformation(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask,
                                   const NmiOptions& options, int64_t* pixels = nullptr);

// NMI of a grey image (CV_8UC1, or CV_8UC3 BGR converted to grey) and a rendered map
// intensity (CV_32FC1), over the pixels where depth_m (CV_32FC1, 0 = no return) has a return.
// a_min/a_max of `options` should be 0/255, b_min/b_max the map's intensity range.
double ImageMapNmi(const cv::Mat& image, const cv::Mat& map_intensity, const cv::Mat& depth_m,
                   const NmiOptions& options, int64_t* pixels = nullptr);

// Edge strength images for the depth-edge variant (for maps without intensity): the Sobel
// gradient magnitude of the grey image (0..~1020 for 8-bit input), and of the inverse depth
// (1/m) over pixels whose 3x3 neighbourhood all has returns (0 elsewhere; `valid` gets 255
// there when given).
cv::Mat ImageEdges(const cv::Mat& image);
cv::Mat InverseDepthEdges(const cv::Mat& depth_m, cv::Mat* valid = nullptr);

// Robust intensity range of a map: the 1st and 99th percentiles of its intensities (of an
// evenly strided sample of at most 100 000 points). [0, 1] when the map has no intensity.
void MapIntensityRange(const PointCloud& map, double* min, double* max);

}  // namespace camloc::localize
