// Turns a colour image, a depth image and (for models with intensity_input) the map
// intensity rendered with it into the network's input planes, as described
// in model_config.h (Normalization). Free of LibTorch, so views can show what the network
// sees.
#pragma once

#include <opencv2/core.hpp>

#include "core/model/model_config.h"

namespace camloc::model {

// Resizes a depth image (CV_32FC1, metres, 0 = no return) to width x height keeping, in
// each output pixel, the nearest return among the source pixels it covers (the nearest
// source pixel when enlarging). Non-finite or negative depths count as no return.
cv::Mat ResizeDepthKeepNearest(const cv::Mat& depth_m, int width, int height);
// The same, also resizing `intensity` (CV_32FC1, the depth's size) so that each output
// pixel takes the intensity of the return the depth keeps (0 where no return).
cv::Mat ResizeDepthKeepNearest(const cv::Mat& depth_m, const cv::Mat& intensity, int width, int height,
                               cv::Mat* intensity_out);

// Inverse-depth plane (CV_32FC1) of a depth image of any size: resized to the input size,
// then near / clamp(d, near, far), 0 = no return.
cv::Mat EncodeDepth(const cv::Mat& depth_m, const ModelConfig& config);
// Inverse-depth plane and intensity plane (both CV_32FC1, input size) of a depth image and
// the intensity rendered with it: clamp(i / intensity_scale, 0, 1) where the resized depth
// has a return, 0 elsewhere. `intensity` must be CV_32FC1 of the depth's size.
void EncodeDepthIntensity(const cv::Mat& depth_m, const cv::Mat& intensity, const ModelConfig& config,
                          cv::Mat* depth_plane, cv::Mat* intensity_plane);

// Three normalised colour planes (CV_32FC3, B, G, R) of an 8-bit BGR image of any size,
// resized to the input size.
cv::Mat EncodeColor(const cv::Mat& bgr, const ModelConfig& config);

// Writes the planes B, G, R, depth (and intensity when `intensity` is not empty), each
// input_height x input_width floats, row-major, to out[0 .. 4*H*W) (or 5*H*W). `color` is
// EncodeColor's output, `depth` and `intensity` EncodeDepth(Intensity)'s.
void WritePlanes(const cv::Mat& color, const cv::Mat& depth, float* out, const cv::Mat& intensity = cv::Mat());

}  // namespace camloc::model
