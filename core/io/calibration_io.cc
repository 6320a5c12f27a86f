#include "core/io/calibration_io.h"

#include <algorithm>
#include <cctype>

#include <cstdint>
#include <Eigen/LU>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "core/io/io_util.h"

namespace camloc::io {
namespace {

using internal::Quote;

// Max entry of |R^T R - I| for a matrix in a calibration file to count as a rotation. KITTI
// files print 7 significant digits, so their rotations are off by ~1e-7.
constexpr double kRotationTolerance = 1e-3;

Status CheckRigid(const std::string& where, const Eigen::Matrix4d& T) {
  const Eigen::RowVector4d last = T.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    std::ostringstream s;
    s << where << ": last row is [" << last << "], expected [0 0 0 1]";
    return Status::Error(s.str());
  }
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > kRotationTolerance || R.determinant() <= 0) {
    std::ostringstream s;
    s << where << ": the 3x3 block is not a rotation (|R^T R - I| = " << ortho
      << ", det = " << R.determinant() << ")";
    return Status::Error(s.str());
  }
  return Status::Ok();
}

// ---- camloc YAML ------------------------------------------------------------------------

// A matrix node: OpenCV's !!opencv-matrix (rows, cols, dt, data), the ROS camera_info map
// (rows, cols, data) or a plain flat sequence of rows*cols numbers.
Result<Eigen::MatrixXd> ReadYamlMatrix(const std::string& path, const cv::FileNode& node,
                                       const std::string& key) {
  const std::string where = path + ": key '" + key + "'";
  cv::FileNode data = node;
  int rows = -1, cols = -1;
  if (node.isMap()) {
    if (node["rows"].empty() || node["cols"].empty() || node["data"].empty())
      return Result<Eigen::MatrixXd>::Error(where + ": expected a matrix with rows, cols and data");
    rows = static_cast<int>(node["rows"]);
    cols = static_cast<int>(node["cols"]);
    data = node["data"];
  }
  if (!data.isSeq())
    return Result<Eigen::MatrixXd>::Error(where + ": expected a matrix (a sequence of numbers)");
  // Nested sequences ([[a, b], [c, d]]) are read row by row.
  std::vector<double> values;
  int nested_rows = 0, nested_cols = -1;
  for (size_t i = 0; i < data.size(); ++i) {
    const cv::FileNode e = data[static_cast<int>(i)];
    if (e.isSeq()) {
      if (nested_cols >= 0 && nested_cols != static_cast<int>(e.size()))
        return Result<Eigen::MatrixXd>::Error(where + ": rows of different lengths");
      nested_cols = static_cast<int>(e.size());
      ++nested_rows;
      for (size_t j = 0; j < e.size(); ++j) {
        if (!e[static_cast<int>(j)].isReal() && !e[static_cast<int>(j)].isInt())
          return Result<Eigen::MatrixXd>::Error(where + ": element (" + std::to_string(i) + ", " +
                                                std::to_string(j) + ") is not a number");
        values.push_back(static_cast<double>(e[static_cast<int>(j)]));
      }
    } else if (e.isReal() || e.isInt()) {
      values.push_back(static_cast<double>(e));
    } else {
      return Result<Eigen::MatrixXd>::Error(where + ": element " + std::to_string(i) +
                                            " is not a number");
    }
  }
  if (nested_rows > 0 && rows < 0) {
    rows = nested_rows;
    cols = nested_cols;
  }
  if (rows < 0) {  // flat sequence: shape decided by the caller
    rows = 1;
    cols = static_cast<int>(values.size());
  }
  if (rows < 1 || cols < 1 || static_cast<int64_t>(rows) * cols != static_cast<int64_t>(values.size()))
    return Result<Eigen::MatrixXd>::Error(where + ": " + std::to_string(values.size()) +
                                          " values for a " + std::to_string(rows) + "x" +
                                          std::to_string(cols) + " matrix");
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      m(r, c) = values[r * cols + c];
      if (!std::isfinite(m(r, c)))
        return Result<Eigen::MatrixXd>::Error(where + ": element (" + std::to_string(r) + ", " +
                                              std::to_string(c) + ") is not finite");
    }
  return m;
}

// A matrix of exactly rows x cols (a flat sequence of rows*cols values is reshaped).
Result<Eigen::MatrixXd> ReadYamlMatrixOfSize(const std::string& path, const cv::FileNode& node,
                                             const std::string& key, int rows, int cols) {
  auto m = ReadYamlMatrix(path, node, key);
  CAMLOC_RETURN_IF_ERROR(m);
  if (m->rows() == 1 && m->cols() == rows * cols && rows != 1) {
    Eigen::MatrixXd r(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) r(i, j) = (*m)(0, i * cols + j);
    return r;
  }
  if (m->rows() != rows || m->cols() != cols)
    return Result<Eigen::MatrixXd>::Error(path + ": key '" + key + "': is " +
                                          std::to_string(m->rows()) + "x" +
                                          std::to_string(m->cols()) + ", expected " +
                                          std::to_string(rows) + "x" + std::to_string(cols));
  return m;
}

Result<int> ReadYamlInt(const std::string& path, const cv::FileNode& node, const std::string& key) {
  if (node.empty() || node.isNone())
    return Result<int>::Error(path + ": missing key '" + key + "' (an integer)");
  double v = 0;
  if (node.isInt()) {
    v = static_cast<int>(node);
  } else if (node.isReal()) {
    v = static_cast<double>(node);
  } else {
    return Result<int>::Error(path + ": key '" + key + "': expected an integer");
  }
  if (v != std::floor(v) || std::abs(v) > 1e9)
    return Result<int>::Error(path + ": key '" + key + "': " + std::to_string(v) +
                              " is not an integer");
  return static_cast<int>(v);
}

Result<Pose> ReadYamlTransform(const std::string& path, const cv::FileNode& node,
                               const std::string& key) {
  auto m = ReadYamlMatrix(path, node, key);
  CAMLOC_RETURN_IF_ERROR(m);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  if (m->rows() == 4 && m->cols() == 4) {
    T = *m;
  } else if (m->rows() == 3 && m->cols() == 4) {
    T.topRows<3>() = *m;
  } else if (m->rows() == 1 && m->cols() == 16) {
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = (*m)(0, i);
  } else if (m->rows() == 1 && m->cols() == 12) {
    for (int i = 0; i < 12; ++i) T(i / 4, i % 4) = (*m)(0, i);
  } else {
    return Result<Pose>::Error(path + ": key '" + key + "': is " + std::to_string(m->rows()) +
                               "x" + std::to_string(m->cols()) + ", expected a 4x4 transform");
  }
  CAMLOC_RETURN_IF_ERROR(CheckRigid(path + ": key '" + key + "'", T));
  return Pose::FromMatrix(T);
}

Result<Calibration> ParseYaml(const std::string& path, const cv::FileStorage& fs) {
  Calibration calib;
  calib.format = "camloc-yaml";
  const cv::FileNode root = fs.root();
  auto width = ReadYamlInt(path, root["image_width"], "image_width");
  CAMLOC_RETURN_IF_ERROR(width);
  auto height = ReadYamlInt(path, root["image_height"], "image_height");
  CAMLOC_RETURN_IF_ERROR(height);

  const cv::FileNode k_node = root["camera_matrix"];
  if (k_node.empty() || k_node.isNone())
    return Result<Calibration>::Error(path + ": missing key 'camera_matrix' (a 3x3 matrix)");
  auto K = ReadYamlMatrixOfSize(path, k_node, "camera_matrix", 3, 3);
  CAMLOC_RETURN_IF_ERROR(K);
  const Eigen::Matrix3d k = *K;
  if (std::abs(k(1, 0)) > 0 || std::abs(k(2, 0)) > 0 || std::abs(k(2, 1)) > 0 ||
      std::abs(k(2, 2) - 1) > 1e-12 || std::abs(k(0, 1)) > 1e-9 * std::abs(k(0, 0)))
    return Result<Calibration>::Error(path + ": key 'camera_matrix': expected [fx 0 cx; 0 fy cy; 0 0 1]");
  calib.camera = PinholeCamera(k(0, 0), k(1, 1), k(0, 2), k(1, 2), *width, *height);

  const cv::FileNode d_node = root["distortion_coefficients"];
  if (!d_node.empty() && !d_node.isNone()) {
    auto d = ReadYamlMatrix(path, d_node, "distortion_coefficients");
    CAMLOC_RETURN_IF_ERROR(d);
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(d->data(), d->size());
    if (v.size() != 4 && v.size() != 5 && v.size() != 8)
      return Result<Calibration>::Error(path + ": key 'distortion_coefficients': " +
                                        std::to_string(v.size()) +
                                        " values, expected 5 (k1 k2 p1 p2 k3) or 4");
    if (v.size() == 8 && v.tail<3>().cwiseAbs().maxCoeff() > 0)
      return Result<Calibration>::Error(path + ": key 'distortion_coefficients': the rational "
                                        "model (k4 k5 k6 non-zero) is not supported; expected k1 k2 p1 p2 k3");
    Distortion& dist = calib.camera.distortion;
    dist.k1 = v(0);
    dist.k2 = v(1);
    dist.p1 = v(2);
    dist.p2 = v(3);
    dist.k3 = v.size() > 4 ? v(4) : 0.0;
  }
  const Status cam_ok = calib.camera.Check();
  if (!cam_ok.ok()) return Result<Calibration>::Error(path + ": " + cam_ok.message());

  const cv::FileNode l_node = root["camera_from_lidar"];
  if (!l_node.empty() && !l_node.isNone()) {
    auto T = ReadYamlTransform(path, l_node, "camera_from_lidar");
    CAMLOC_RETURN_IF_ERROR(T);
    calib.camera_from_lidar = *T;
  }
  const cv::FileNode v_node = root["camera_from_vehicle"];
  if (!v_node.empty() && !v_node.isNone()) {
    auto T = ReadYamlTransform(path, v_node, "camera_from_vehicle");
    CAMLOC_RETURN_IF_ERROR(T);
    calib.camera_from_vehicle = *T;
  }
  return calib;
}

cv::Mat ToCv(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  return out;
}

// ---- KITTI calib.txt --------------------------------------------------------------------

struct KittiEntry {
  std::vector<double> values;
  int line = 0;
};

Result<std::map<std::string, KittiEntry>> ParseKittiLines(const std::string& path,
                                                          const std::string& text) {
  std::map<std::string, KittiEntry> entries;
  internal::LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = internal::Trim(line);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = path + ":" + std::to_string(lines.line_number()) + ": ";
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0)
      return Result<std::map<std::string, KittiEntry>>::Error(
          where + "expected 'NAME: values' (P0..P3, R0_rect, Tr_velo_to_cam), found " + Quote(line));
    const std::string key(internal::Trim(line.substr(0, colon)));
    KittiEntry e;
    e.line = lines.line_number();
    const auto tok = internal::Split(line.substr(colon + 1), " \t");
    for (size_t i = 0; i < tok.size(); ++i) {
      double v;
      if (!internal::ParseDouble(tok[i], &v) || !std::isfinite(v))
        return Result<std::map<std::string, KittiEntry>>::Error(
            where + key + " value " + std::to_string(i + 1) + " is " + Quote(tok[i]) +
            ", expected a finite number");
      e.values.push_back(v);
    }
    entries[key] = std::move(e);
  }
  if (entries.empty())
    return Result<std::map<std::string, KittiEntry>>::Error(
        path + ": empty file, expected a KITTI calib.txt (P0..P3, R0_rect, Tr_velo_to_cam)");
  return entries;
}

// The entry under the first of `names` present, with exactly `n` values.
Result<const KittiEntry*> FindKitti(const std::string& path,
                                    const std::map<std::string, KittiEntry>& entries,
                                    std::initializer_list<const char*> names, size_t n,
                                    bool required) {
  for (const char* name : names) {
    const auto it = entries.find(name);
    if (it == entries.end()) continue;
    if (it->second.values.size() != n)
      return Result<const KittiEntry*>::Error(path + ":" + std::to_string(it->second.line) + ": " +
                                              name + " has " + std::to_string(it->second.values.size()) +
                                              " values, expected " + std::to_string(n));
    return &it->second;
  }
  if (!required) return static_cast<const KittiEntry*>(nullptr);
  std::string list;
  for (const char* name : names) list += (list.empty() ? "'" : " or '") + std::string(name) + "'";
  return Result<const KittiEntry*>::Error(path + ": missing key " + list + " (" +
                                          std::to_string(n) + " values)");
}

Eigen::Matrix<double, 3, 4> Rows3x4(const std::vector<double>& v) {
  Eigen::Matrix<double, 3, 4> m;
  for (int i = 0; i < 12; ++i) m(i / 4, i % 4) = v[i];
  return m;
}

Eigen::Matrix4d Pad(const Eigen::Matrix<double, 3, 4>& m) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topRows<3>() = m;
  return T;
}

// The structure of the YAML camloc reads, checked line by line before OpenCV parses it:
// OpenCV 4.6's YAML parser can loop forever on some malformed text (found by fuzzing,
// tests/data/fuzz/calib_yaml/opencv-hang-*.yaml), so text that is not made of
// `key: value` lines, `- item` lines, comments, directives and [ ... ] / { ... } flow
// collections (which may span lines) is refused here with its line number.
bool OpensQuote(const std::string& s, size_t i) {
  if (s[i] != '"' && s[i] != '\'') return false;
  if (i == 0) return true;
  const char p = s[i - 1];
  return p == ' ' || p == '\t' || p == ':' || p == '[' || p == '{' || p == ',';
}

bool IsName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

bool IsQuoted(const std::string& s) {
  return s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front() &&
         s.find(s.front(), 1) == s.size() - 1;
}

// A number (1, -2.5e+03, .5), words (plumb_bob, bob's rig) or a tag (!!opencv-matrix).
bool IsPlainScalar(const std::string& s) {
  if (s.rfind("!!", 0) == 0) {
    const std::string tag = s.substr(2);
    if (tag.empty()) return false;
    for (char c : tag)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
    return true;
  }
  // Words: letters, digits, blanks and _ . + - / ' ( ), starting with a letter, digit,
  // '_', '.', '+' or '-' (not "-" alone, nor "---").
  const unsigned char first = static_cast<unsigned char>(s[0]);
  if (!(std::isalnum(first) || first == '_' || first == '.' || first == '+' || first == '-')) return false;
  if (s == "-" || s.find("--") != std::string::npos) return false;
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == ' ' || c == '_' || c == '.' || c == '+' || c == '-' || c == '/' || c == '\'' ||
          c == '(' || c == ')'))
      return false;
  }
  return true;
}

Status CheckYamlSubset(const std::string& path, const std::string& text) {
  int depth = 0;  // of [ and { across lines
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Drop a comment: '#' at the start or after a blank, outside quotes.
    char quote = 0;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (OpensQuote(line, i)) {
        quote = c;
      } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        line.resize(i);
        break;
      }
    }
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    const std::string t(internal::Trim(line));
    const int depth_at_start = depth;
    quote = 0;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (OpensQuote(line, i)) quote = c;
      else if (c == '[' || c == '{') ++depth;
      else if (c == ']' || c == '}') {
        if (--depth < 0) return Status::Error(where + "'" + std::string(1, c) + "' closes nothing");
      }
    }
    if (quote) return Status::Error(where + "unterminated quoted string");
    if (depth > 64) return Status::Error(where + "lists nested more than 64 deep");
    if (t.empty() || depth_at_start > 0) continue;  // blank, or inside a flow collection
    if (t[0] == '%' || t == "---" || t == "...") continue;  // directive, document markers
    std::string rest = t;
    if (rest.rfind("- ", 0) == 0 || rest == "-") {  // block sequence item
      rest = std::string(internal::Trim(rest.substr(1)));
      if (rest.empty() || rest[0] == '[' || rest[0] == '{' || rest.find(':') == std::string::npos) continue;
    }
    // key: value, key:, "key": value
    size_t colon = std::string::npos;
    quote = 0;
    for (size_t i = 0; i < rest.size(); ++i) {
      const char c = rest[i];
      if (quote) {
        if (c == quote) quote = 0;
      } else if (OpensQuote(rest, i)) {
        quote = c;
      } else if (c == ':' && (i + 1 == rest.size() || rest[i + 1] == ' ' || rest[i + 1] == '\t')) {
        colon = i;
        break;
      } else if (c == '[' || c == '{' || c == ']' || c == '}' || c == ',') {
        break;
      }
    }
    if (colon == std::string::npos || colon == 0)
      return Status::Error(where + "expected 'key: value', '- item', a comment or a [ ... ] list, got '" + t +
                           "'");
    // Keys are names (or quoted); a plain value is a number, a name or a !!tag. Fuzzing found
    // OpenCV hangs on keys like "---ls" and "d---ortion_coefficients".
    const std::string key = rest.substr(0, colon);
    if (!IsName(key) && !IsQuoted(key)) return Status::Error(where + "a key must be a name, got '" + key + "'");
    const std::string value(internal::Trim(rest.substr(colon + 1)));
    if (!value.empty() && value[0] != '[' && value[0] != '{' && !IsQuoted(value) && !IsPlainScalar(value))
      return Status::Error(where + "the value of '" + key + "' is not a number, a name, a quoted string or a list: '" +
                           value + "'");
  }
  if (depth > 0) return Status::Error(path + ": a '[' or '{' is never closed");
  return Status::Ok();
}

}  // namespace

Eigen::Matrix<double, 3, 4> Calibration::Kitti::ProjectionFromVelodyne() const {
  Eigen::Matrix4d R = Eigen::Matrix4d::Identity();
  R.topLeftCorner<3, 3>() = R0_rect;
  return P[camera_index] * R * Pad(Tr_velo_to_cam);
}

Result<Calibration> ReadCalibrationYaml(const std::string& path) {
  std::string text;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &text));
  if (internal::Trim(text).empty())
    return Result<Calibration>::Error(path + ": empty file, expected a camloc calib.yaml");
  CAMLOC_RETURN_IF_ERROR(CheckYamlSubset(path, text));
  try {
    // Parsed from memory so that the file is read once and the messages name it.
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY |
                                 cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened())
      return Result<Calibration>::Error(path + ": not a YAML file OpenCV can read");
    return ParseYaml(path, fs);
  } catch (const cv::Exception& e) {
    return Result<Calibration>::Error(path + ": malformed YAML: " + e.err);
  } catch (const std::exception& e) {
    return Result<Calibration>::Error(path + ": malformed YAML: " + e.what());
  }
}

Result<Calibration> ReadKittiCalibration(const std::string& path, int camera_index, int width,
                                         int height) {
  if (camera_index < 0 || camera_index > 3)
    return Result<Calibration>::Error(path + ": camera index " + std::to_string(camera_index) +
                                      " out of range, expected 0..3");
  if (width < 0 || height < 0 || (width == 0) != (height == 0))
    return Result<Calibration>::Error(path + ": image size " + std::to_string(width) + "x" +
                                      std::to_string(height) + " must be both positive or both 0");
  std::string text;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &text));
  auto entries = ParseKittiLines(path, text);
  CAMLOC_RETURN_IF_ERROR(entries);

  Calibration::Kitti kitti;
  kitti.camera_index = camera_index;
  for (int i = 0; i < 4; ++i) {
    const std::string name = "P" + std::to_string(i);
    auto e = FindKitti(path, *entries, {name.c_str()}, 12, i == camera_index);
    CAMLOC_RETURN_IF_ERROR(e);
    if (*e) kitti.P[i] = Rows3x4((*e)->values);
  }
  auto r0 = FindKitti(path, *entries, {"R0_rect", "R_rect"}, 9, false);
  CAMLOC_RETURN_IF_ERROR(r0);
  if (*r0) {
    for (int i = 0; i < 9; ++i) kitti.R0_rect(i / 3, i % 3) = (*r0)->values[i];
    kitti.has_R0_rect = true;
    CAMLOC_RETURN_IF_ERROR(CheckRigid(path + ":" + std::to_string((*r0)->line) + ": R0_rect",
                                      [&] {
                                        Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
                                        T.topLeftCorner<3, 3>() = kitti.R0_rect;
                                        return T;
                                      }()));
  }
  // "Tr" is the odometry benchmark's name (velodyne to rectified camera 0).
  auto tr = FindKitti(path, *entries, {"Tr_velo_to_cam", "Tr_velo_cam", "Tr"}, 12, true);
  CAMLOC_RETURN_IF_ERROR(tr);
  kitti.Tr_velo_to_cam = Rows3x4((*tr)->values);
  CAMLOC_RETURN_IF_ERROR(CheckRigid(path + ":" + std::to_string((*tr)->line) + ": Tr_velo_to_cam",
                                    Pad(kitti.Tr_velo_to_cam)));
  auto imu = FindKitti(path, *entries, {"Tr_imu_to_velo", "Tr_imu_velo"}, 12, false);
  CAMLOC_RETURN_IF_ERROR(imu);
  if (*imu) kitti.Tr_imu_to_velo = Rows3x4((*imu)->values);

  // P = K [I | t]: a rectified projection; its fourth column is the offset of camera i from
  // camera 0, seen through K (STACK-NOTES: dropping it shifts points by pixels).
  const Eigen::Matrix<double, 3, 4>& P = kitti.P[camera_index];
  const Eigen::Matrix3d K = P.leftCols<3>();
  const std::string pname = "P" + std::to_string(camera_index);
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || std::abs(K(2, 2) - 1) > 1e-9 ||
      std::abs(K(0, 1)) > 1e-9 * std::abs(K(0, 0)) || !(K(0, 0) > 0) || !(K(1, 1) > 0))
    return Result<Calibration>::Error(path + ": " + pname +
                                      " is not a rectified projection K [I | t] (expected "
                                      "[fx 0 cx tx; 0 fy cy ty; 0 0 1 tz])");
  const Eigen::Vector3d t = K.inverse() * P.col(3);
  Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
  offset.topRightCorner<3, 1>() = t;
  Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity();
  R0.topLeftCorner<3, 3>() = kitti.R0_rect;
  const Eigen::Matrix4d cam_from_velo = offset * R0 * Pad(kitti.Tr_velo_to_cam);

  Calibration calib;
  calib.format = "kitti";
  calib.camera = PinholeCamera(K(0, 0), K(1, 1), K(0, 2), K(1, 2), width, height);
  calib.size_known = width > 0;
  calib.camera_from_lidar = Pose::FromMatrix(cam_from_velo);
  kitti.camera_from_velodyne_exact = cam_from_velo.topRows<3>();
  calib.kitti = kitti;
  return calib;
}

Result<Calibration> ReadCalibration(const std::string& path, int width, int height) {
  const std::string ext = internal::Extension(path);
  if (ext == ".yaml" || ext == ".yml") return ReadCalibrationYaml(path);
  std::string head;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &head));
  if (head.rfind("%YAML", 0) == 0) return ReadCalibrationYaml(path);
  return ReadKittiCalibration(path, 2, width, height);
}

Status WriteCalibrationYaml(const std::string& path, const Calibration& calib) {
  const Status cam_ok = calib.camera.Check();
  if (!cam_ok.ok()) return Status::Error(path + ": not written: " + cam_ok.message());
  std::string text;
  try {
    cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY |
                                    cv::FileStorage::FORMAT_YAML);
    fs.writeComment("camloc camera calibration: pinhole K (pixels), distortion k1 k2 p1 p2 k3,\n"
                    "camera_from_lidar maps LiDAR points (metres) into the OpenCV camera frame.");
    fs << "image_width" << calib.camera.width;
    fs << "image_height" << calib.camera.height;
    fs << "camera_matrix" << ToCv(calib.camera.K());
    const Distortion& d = calib.camera.distortion;
    Eigen::MatrixXd dist(1, 5);
    dist << d.k1, d.k2, d.p1, d.p2, d.k3;
    fs << "distortion_coefficients" << ToCv(dist);
    fs << "camera_from_lidar" << ToCv(calib.camera_from_lidar.Matrix());
    if (calib.camera_from_vehicle)
      fs << "camera_from_vehicle" << ToCv(calib.camera_from_vehicle->Matrix());
    text = fs.releaseAndGetString();
  } catch (const cv::Exception& e) {
    return Status::Error(path + ": cannot format YAML: " + e.err);
  }
  return internal::WriteFileAtomic(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

}  // namespace camloc::io
