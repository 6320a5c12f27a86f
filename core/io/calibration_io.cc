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
#include "core/io/yaml_reader.h"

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

using internal::YamlNode;

// "path:LINE: key 'name'", for messages about a value.
std::string Where(const std::string& path, const YamlNode& node, const std::string& key) {
  return path + ":" + std::to_string(node.line) + ": key '" + key + "'";
}

bool Present(const YamlNode* node) { return node != nullptr && !node->IsNull(); }

Result<int> ReadYamlInt(const std::string& path, const YamlNode* node, const std::string& key) {
  if (!Present(node)) return Result<int>::Error(path + ": missing key '" + key + "' (an integer)");
  double v = 0;
  if (!node->AsNumber(&v))
    return Result<int>::Error(Where(path, *node, key) + ": expected an integer, got " +
                              (node->IsScalar() ? Quote(node->scalar) : std::string("a list")));
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 1e9)
    return Result<int>::Error(Where(path, *node, key) + ": " + Quote(node->scalar) + " is not an integer");
  return static_cast<int>(v);
}

// A matrix node: OpenCV's !!opencv-matrix (rows, cols, dt, data), the ROS camera_info map
// (rows, cols, data), a flat sequence of numbers (1 x n; the caller reshapes it) or a
// sequence of rows ([[a, b], [c, d]]).
Result<Eigen::MatrixXd> ReadYamlMatrix(const std::string& path, const YamlNode& node,
                                       const std::string& key) {
  using R = Result<Eigen::MatrixXd>;
  const std::string where = Where(path, node, key);
  const YamlNode* data = &node;
  int rows = -1, cols = -1;
  if (node.IsMap()) {
    const YamlNode* r = node.Find("rows");
    const YamlNode* c = node.Find("cols");
    data = node.Find("data");
    if (!Present(r) || !Present(c) || !Present(data))
      return R::Error(where + ": expected a matrix with rows, cols and data");
    auto rv = ReadYamlInt(path, r, key + ".rows");
    CAMLOC_RETURN_IF_ERROR(rv);
    auto cv = ReadYamlInt(path, c, key + ".cols");
    CAMLOC_RETURN_IF_ERROR(cv);
    rows = *rv;
    cols = *cv;
    if (rows < 1 || cols < 1)
      return R::Error(where + ": a " + std::to_string(rows) + "x" + std::to_string(cols) +
                      " matrix; rows and cols must be positive");
  }
  if (!data->IsSeq()) return R::Error(where + ": expected a matrix (a list of numbers)");
  std::vector<double> values;
  int nested_rows = 0, nested_cols = -1;
  for (size_t i = 0; i < data->items.size(); ++i) {
    const YamlNode& e = data->items[i];
    double v = 0;
    if (e.IsSeq()) {
      if (nested_cols >= 0 && nested_cols != static_cast<int>(e.items.size()))
        return R::Error(where + ": rows of different lengths (line " + std::to_string(e.line) + ")");
      if (nested_rows != static_cast<int>(i)) return R::Error(where + ": a mix of numbers and rows");
      nested_cols = static_cast<int>(e.items.size());
      ++nested_rows;
      for (size_t j = 0; j < e.items.size(); ++j) {
        if (!e.items[j].AsNumber(&v))
          return R::Error(where + ": element (" + std::to_string(i) + ", " + std::to_string(j) +
                          ") is not a number (line " + std::to_string(e.items[j].line) + ")");
        values.push_back(v);
      }
    } else if (e.AsNumber(&v)) {
      if (nested_rows > 0) return R::Error(where + ": a mix of numbers and rows");
      values.push_back(v);
    } else {
      return R::Error(where + ": element " + std::to_string(i) + " is not a number (line " +
                      std::to_string(e.line) + ")");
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
    return R::Error(where + ": " + std::to_string(values.size()) + " values for a " + std::to_string(rows) +
                    "x" + std::to_string(cols) + " matrix");
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      m(r, c) = values[static_cast<size_t>(r) * cols + c];
      if (!std::isfinite(m(r, c)))
        return R::Error(where + ": element (" + std::to_string(r) + ", " + std::to_string(c) + ") is not finite");
    }
  return m;
}

// A matrix of exactly rows x cols (a flat sequence of rows*cols values is reshaped).
Result<Eigen::MatrixXd> ReadYamlMatrixOfSize(const std::string& path, const YamlNode& node,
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
    return Result<Eigen::MatrixXd>::Error(Where(path, node, key) + ": is " + std::to_string(m->rows()) + "x" +
                                          std::to_string(m->cols()) + ", expected " + std::to_string(rows) +
                                          "x" + std::to_string(cols));
  return m;
}

Result<Pose> ReadYamlTransform(const std::string& path, const YamlNode& node, const std::string& key) {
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
    return Result<Pose>::Error(Where(path, node, key) + ": is " + std::to_string(m->rows()) + "x" +
                               std::to_string(m->cols()) + ", expected a 4x4 transform");
  }
  CAMLOC_RETURN_IF_ERROR(CheckRigid(Where(path, node, key), T));
  return Pose::FromMatrix(T);
}

Result<Calibration> ParseCalibrationYaml(const std::string& path, const YamlNode& root) {
  using R = Result<Calibration>;
  if (!root.IsMap()) return R::Error(path + ": expected a map of keys (image_width, camera_matrix, ...)");
  Calibration calib;
  calib.format = "camloc-yaml";
  auto width = ReadYamlInt(path, root.Find("image_width"), "image_width");
  CAMLOC_RETURN_IF_ERROR(width);
  auto height = ReadYamlInt(path, root.Find("image_height"), "image_height");
  CAMLOC_RETURN_IF_ERROR(height);

  const YamlNode* k_node = root.Find("camera_matrix");
  if (!Present(k_node)) return R::Error(path + ": missing key 'camera_matrix' (a 3x3 matrix)");
  auto K = ReadYamlMatrixOfSize(path, *k_node, "camera_matrix", 3, 3);
  CAMLOC_RETURN_IF_ERROR(K);
  const Eigen::Matrix3d k = *K;
  if (std::abs(k(1, 0)) > 0 || std::abs(k(2, 0)) > 0 || std::abs(k(2, 1)) > 0 ||
      std::abs(k(2, 2) - 1) > 1e-12 || std::abs(k(0, 1)) > 1e-9 * std::abs(k(0, 0)))
    return R::Error(Where(path, *k_node, "camera_matrix") + ": expected [fx 0 cx; 0 fy cy; 0 0 1]");
  calib.camera = PinholeCamera(k(0, 0), k(1, 1), k(0, 2), k(1, 2), *width, *height);

  const YamlNode* d_node = root.Find("distortion_coefficients");
  if (Present(d_node)) {
    const std::string where = Where(path, *d_node, "distortion_coefficients");
    auto d = ReadYamlMatrix(path, *d_node, "distortion_coefficients");
    CAMLOC_RETURN_IF_ERROR(d);
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(d->data(), d->size());
    if (v.size() != 4 && v.size() != 5 && v.size() != 8)
      return R::Error(where + ": " + std::to_string(v.size()) + " values, expected 5 (k1 k2 p1 p2 k3) or 4");
    if (v.size() == 8 && v.tail<3>().cwiseAbs().maxCoeff() > 0)
      return R::Error(where + ": the rational model (k4 k5 k6 non-zero) is not supported; expected k1 k2 p1 p2 k3");
    Distortion& dist = calib.camera.distortion;
    dist.k1 = v(0);
    dist.k2 = v(1);
    dist.p1 = v(2);
    dist.p2 = v(3);
    dist.k3 = v.size() > 4 ? v(4) : 0.0;
  }
  const Status cam_ok = calib.camera.Check();
  if (!cam_ok.ok()) return R::Error(path + ": " + cam_ok.message());

  if (const YamlNode* l_node = root.Find("camera_from_lidar"); Present(l_node)) {
    auto T = ReadYamlTransform(path, *l_node, "camera_from_lidar");
    CAMLOC_RETURN_IF_ERROR(T);
    calib.camera_from_lidar = *T;
  }
  if (const YamlNode* v_node = root.Find("camera_from_vehicle"); Present(v_node)) {
    auto T = ReadYamlTransform(path, *v_node, "camera_from_vehicle");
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
  // camloc's own reader: OpenCV's YAML parser can loop forever on malformed text.
  auto root = internal::ParseYaml(path, text);
  CAMLOC_RETURN_IF_ERROR(root);
  return ParseCalibrationYaml(path, *root);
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
