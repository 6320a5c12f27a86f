#include "core/io/image_io.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/io/io_util.h"

namespace camloc::io {
namespace {

namespace fs = std::filesystem;

// OpenCV's imread returns an empty Mat for a missing file and for a corrupt one alike; look
// first so that the message says which.
Status CheckReadable(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Status::Error(path + ": no such file");
  if (fs::is_directory(path, ec)) return Status::Error(path + ": is a directory, expected an image");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open: " + std::strerror(errno));
  if (fs::file_size(path, ec) == 0) return Status::Error(path + ": empty file, expected an image");
  return Status::Ok();
}

Result<cv::Mat> Imread(const std::string& path, int flags) {
  CAMLOC_RETURN_IF_ERROR(CheckReadable(path));
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    return Result<cv::Mat>::Error(path + ": cannot decode: " + e.err);
  }
  if (m.empty())
    return Result<cv::Mat>::Error(path + ": not an image OpenCV can decode (truncated, or not "
                                  "PNG/JPEG/TIFF/...)");
  return m;
}

bool IsTiff(const std::string& ext) { return ext == ".tif" || ext == ".tiff"; }

Status Imwrite(const std::string& path, const cv::Mat& image) {
  return internal::WriteViaTempPath(path, [&](const std::string& tmp) -> Status {
    try {
      if (!cv::imwrite(tmp, image))
        return Status::Error(path + ": OpenCV could not write a " + TypeName(image.type()) +
                             " image in this format");
    } catch (const cv::Exception& e) {
      return Status::Error(path + ": cannot write: " + e.err);
    }
    return Status::Ok();
  });
}

}  // namespace

std::string DepthName(int cv_depth) {
  switch (cv_depth) {
    case CV_8U: return "8U";
    case CV_8S: return "8S";
    case CV_16U: return "16U";
    case CV_16S: return "16S";
    case CV_32S: return "32S";
    case CV_32F: return "32F";
    case CV_64F: return "64F";
    case CV_16F: return "16F";
  }
  return "unknown";
}

std::string TypeName(int cv_type) {
  return DepthName(CV_MAT_DEPTH(cv_type)) + "C" + std::to_string(CV_MAT_CN(cv_type));
}

Result<cv::Mat> ReadImageUnchanged(const std::string& path) {
  return Imread(path, cv::IMREAD_UNCHANGED);
}

Result<cv::Mat> ReadColorImage(const std::string& path) { return Imread(path, cv::IMREAD_COLOR); }

Result<cv::Mat> ReadGrayImage(const std::string& path) { return Imread(path, cv::IMREAD_GRAYSCALE); }

Result<cv::Mat> ReadDepth(const std::string& path) {
  const std::string ext = internal::Extension(path);
  if (ext != ".png" && !IsTiff(ext))
    return Result<cv::Mat>::Error(path + ": depth images must be .png (16-bit millimetres) or "
                                  ".tif/.tiff (float32 metres)");
  auto raw = Imread(path, cv::IMREAD_UNCHANGED);
  CAMLOC_RETURN_IF_ERROR(raw);
  if (ext == ".png") {
    if (raw->type() != CV_16UC1)
      return Result<cv::Mat>::Error(path + ": is " + TypeName(raw->type()) +
                                    ", expected a 16-bit single-channel PNG (16UC1, millimetres)");
    cv::Mat depth;
    raw->convertTo(depth, CV_32F, 1e-3);  // millimetres -> metres; 0 stays 0 (no return)
    return depth;
  }
  if (raw->type() != CV_32FC1)
    return Result<cv::Mat>::Error(path + ": is " + TypeName(raw->type()) +
                                  ", expected a float32 single-channel TIFF (32FC1, metres)");
  cv::Mat depth = *raw;
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (!std::isfinite(row[c])) {
        row[c] = 0.0f;  // NaN / inf written by other tools mean "no return"
      } else if (row[c] < 0) {
        return Result<cv::Mat>::Error(path + ": negative depth " + std::to_string(row[c]) +
                                      " at pixel (x " + std::to_string(c) + ", y " +
                                      std::to_string(r) + "); expected metres >= 0");
      }
    }
  }
  return depth;
}

Status WriteDepth(const std::string& path, const cv::Mat& depth_m) {
  if (depth_m.empty()) return Status::Error(path + ": not written: the depth image is empty");
  if (depth_m.type() != CV_32FC1)
    return Status::Error(path + ": not written: depth is " + TypeName(depth_m.type()) +
                         ", expected 32FC1 (metres)");
  const std::string ext = internal::Extension(path);
  if (ext == ".png") {
    cv::Mat mm(depth_m.size(), CV_16UC1);
    for (int r = 0; r < depth_m.rows; ++r) {
      const float* in = depth_m.ptr<float>(r);
      uint16_t* out = mm.ptr<uint16_t>(r);
      for (int c = 0; c < depth_m.cols; ++c) {
        const float d = in[c];
        // Non-finite or non-positive: no return. Beyond 65.535 m: saturate.
        if (!(d > 0) || !std::isfinite(d)) out[c] = 0;
        else out[c] = static_cast<uint16_t>(std::min(65535.0, std::round(d * 1000.0)));
      }
    }
    return Imwrite(path, mm);
  }
  if (IsTiff(ext)) return Imwrite(path, depth_m);
  return Status::Error(path + ": depth images must be written as .png (16-bit millimetres) or "
                       ".tif/.tiff (float32 metres)");
}

Status WriteImage(const std::string& path, const cv::Mat& image) {
  if (image.empty()) return Status::Error(path + ": not written: the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    return Status::Error(path + ": not written: image is " + TypeName(image.type()) +
                         ", expected 8-bit with 1, 3 or 4 channels");
  return Imwrite(path, image);
}

}  // namespace camloc::io
