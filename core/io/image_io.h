// Images through OpenCV. Depth convention everywhere in camloc: float32 metres, 0 = no
// return. On disk: 16-bit PNG in millimetres (0 = none), or float32 TIFF in metres.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "core/base/status.h"

namespace camloc::io {

Result<cv::Mat> ReadColorImage(const std::string& path);  // CV_8UC3, BGR
Result<cv::Mat> ReadGrayImage(const std::string& path);   // CV_8UC1
// .png: 16-bit millimetres -> metres; .tif/.tiff: float32 metres. Returns CV_32FC1.
Result<cv::Mat> ReadDepth(const std::string& path);
// CV_32FC1 metres in. .png: rounded to millimetres, values above 65.535 m saturate;
// .tif/.tiff: float32 as is.
Status WriteDepth(const std::string& path, const cv::Mat& depth_m);
Status WriteImage(const std::string& path, const cv::Mat& image);  // 8-bit, any OpenCV format

// The image as stored (any depth and channel count, OpenCV's IMREAD_UNCHANGED), for
// inspection. Errors name the file.
Result<cv::Mat> ReadImageUnchanged(const std::string& path);
// "8U", "16U", "32F", ... and "8UC3"-style names for messages and `camloc-cli info`.
std::string DepthName(int cv_depth);
std::string TypeName(int cv_type);

}  // namespace camloc::io
