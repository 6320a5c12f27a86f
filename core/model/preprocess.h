// Turns a colour image and a depth image into the network's 4 input planes, as described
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

// Inverse-depth plane (CV_32FC1) of a depth image of any size: resized to the input size,
// then near / clamp(d, near, far), 0 = no return.
cv::Mat EncodeDepth(const cv::Mat& depth_m, const ModelConfig& config);

// Three normalised colour planes (CV_32FC3, B, G, R) of an 8-bit BGR image of any size,
// resized to the input size.
cv::Mat EncodeColor(const cv::Mat& bgr, const ModelConfig& config);

// Writes the 4 planes (B, G, R, depth), each input_height x input_width floats, row-major,
// to out[0 .. 4*H*W). `color` is EncodeColor's output, `depth` EncodeDepth's.
void WritePlanes(const cv::Mat& color, const cv::Mat& depth, float* out);

}  // namespace camloc::model
