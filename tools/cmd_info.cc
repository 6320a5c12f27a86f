// `camloc-cli info PATH [--json]`: what a file holds. Point clouds (PCD, PLY, KITTI .bin),
// trajectories (TUM, KITTI, EuRoC), calibrations (camloc YAML, KITTI calib.txt), 4x4
// transforms (a text matrix such as small_gicp's T_target_source.txt) and images.
#include <unistd.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/geometry/pose.h"
#include "core/map/manhattan_axes.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

template <typename Derived>
ordered_json MatrixJson(const Eigen::MatrixBase<Derived>& m) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < m.rows(); ++r) {
    ordered_json row = ordered_json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

ordered_json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// A rigid transform as matrix, translation (m), roll/pitch/yaw (deg, see pose.h) and angle.
ordered_json PoseJson(const Pose& p) {
  ordered_json j;
  j["matrix"] = MatrixJson(p.Matrix());
  j["translation_m"] = Vec3Json(p.translation());
  j["rpy_deg"] = Vec3Json(RollPitchYawFromQuaternion(p.rotation()) * (180.0 / M_PI));
  j["rotation_angle_deg"] = RadToDeg(RotationAngle(p.rotation()));
  return j;
}

ordered_json BoundsJson(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  ordered_json j;
  j["min"] = Vec3Json(lo);
  j["max"] = Vec3Json(hi);
  j["extent"] = Vec3Json(hi - lo);
  return j;
}

// ---- the kinds of file ------------------------------------------------------------------

Result<ordered_json> DescribePointCloud(const std::string& path) {
  io::PointCloudFileInfo info;
  ConsoleProgress progress(nullptr, 0.5, ::isatty(2) != 0);
  auto cloud = io::ReadPointCloud(path, &info, &progress);
  progress.Finish();
  CAMLOC_RETURN_IF_ERROR(cloud);
  ordered_json j;
  j["kind"] = "point_cloud";
  j["format"] = info.format;
  j["fields"] = info.fields;
  j["points_in_file"] = info.points_in_file;
  j["points"] = cloud->size();
  j["dropped_non_finite"] = info.dropped_non_finite;
  j["has_intensity"] = cloud->has_intensity();
  if (cloud->has_intensity() && !cloud->empty()) {
    const auto [lo, hi] = std::minmax_element(cloud->intensity.begin(), cloud->intensity.end());
    j["intensity_range"] = {*lo, *hi};
  }
  if (!cloud->empty()) {
    Eigen::Vector3f lo, hi;
    cloud->Bounds(&lo, &hi);
    j["bounds_m"] = BoundsJson(lo.cast<double>(), hi.cast<double>());
    // The directions it is built along (what the Manhattan rotation stage of localize uses).
    const auto axes = map::EstimateManhattanAxes(*cloud);
    if (axes.ok()) {
      ordered_json a;
      a["yaw_deg"] = axes->yaw_rad * 180.0 / M_PI;
      if (std::isfinite(axes->tilt_deg)) a["tilt_deg"] = axes->tilt_deg;
      a["wall_patches"] = axes->wall_patches;
      a["floor_patches"] = axes->floor_patches;
      a["walls_on_axes"] = axes->inlier_share;
      a["points_used"] = axes->points_used;
      j["manhattan_axes"] = a;
    } else {
      j["manhattan_axes"] = "none (" + axes.message() + ")";
    }
  }
  return j;
}

Result<ordered_json> DescribeTrajectory(const std::string& path) {
  auto format = io::DetectTrajectoryFormat(path);
  CAMLOC_RETURN_IF_ERROR(format);
  auto traj = io::ReadTrajectory(path, *format);
  CAMLOC_RETURN_IF_ERROR(traj);
  ordered_json j;
  j["kind"] = "trajectory";
  j["format"] = io::ToString(*format);
  j["poses"] = traj->size();
  j["has_timestamps"] = traj->has_stamps;
  if (traj->has_stamps) {
    j["time_span_s"] = {traj->stamps.front(), traj->stamps.back()};
    j["duration_s"] = traj->Duration();
    if (traj->Duration() > 0) j["rate_hz"] = (traj->size() - 1) / traj->Duration();
  }
  j["path_length_m"] = traj->PathLength();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : traj->poses) {
    lo = lo.cwiseMin(p.translation());
    hi = hi.cwiseMax(p.translation());
  }
  j["bounds_m"] = BoundsJson(lo, hi);
  j["first_pose"] = PoseJson(traj->poses.front());
  return j;
}

// KITTI object folders keep image_2/<id>.png beside calib/<id>.txt: take the size from it.
std::string SiblingImage(const std::string& calib_path) {
  const fs::path p(calib_path);
  const fs::path img = p.parent_path().parent_path() / "image_2" / (p.stem().string() + ".png");
  std::error_code ec;
  return fs::exists(img, ec) ? img.string() : std::string();
}

Result<ordered_json> DescribeCalibration(const std::string& path, int width, int height) {
  std::string size_from;
  const bool yaml = Lower(fs::path(path).extension().string()) == ".yaml" ||
                    Lower(fs::path(path).extension().string()) == ".yml";
  if (!yaml && width == 0) {
    const std::string img = SiblingImage(path);
    if (!img.empty()) {
      auto m = io::ReadImageUnchanged(img);
      if (m.ok()) {
        width = m->cols;
        height = m->rows;
        size_from = img;
      }
    }
  }
  auto calib = io::ReadCalibration(path, width, height);
  CAMLOC_RETURN_IF_ERROR(calib);
  const PinholeCamera& cam = calib->camera;
  ordered_json j;
  j["kind"] = "calibration";
  j["format"] = calib->format;
  if (calib->size_known) {
    j["image_size"] = {cam.width, cam.height};
    if (!size_from.empty()) j["image_size_from"] = size_from;
  } else {
    j["image_size"] = "unknown (KITTI calib.txt holds none)";
  }
  j["intrinsics"] = {{"fx", cam.fx}, {"fy", cam.fy}, {"cx", cam.cx}, {"cy", cam.cy}};
  if (calib->size_known && cam.fx > 0) {
    j["fov_deg"] = {RadToDeg(2 * std::atan(cam.width / (2 * cam.fx))),
                    RadToDeg(2 * std::atan(cam.height / (2 * cam.fy)))};
  }
  const Distortion& d = cam.distortion;
  j["distortion"] = {{"k1", d.k1}, {"k2", d.k2}, {"p1", d.p1}, {"p2", d.p2}, {"k3", d.k3}};
  j["camera_from_lidar"] = PoseJson(calib->camera_from_lidar);
  if (calib->camera_from_vehicle) j["camera_from_vehicle"] = PoseJson(*calib->camera_from_vehicle);
  if (calib->kitti) {
    const auto& k = *calib->kitti;
    ordered_json kj;
    kj["camera_index"] = k.camera_index;
    for (int i = 0; i < 4; ++i) kj["P" + std::to_string(i)] = MatrixJson(k.P[i]);
    kj["R0_rect"] = k.has_R0_rect ? MatrixJson(k.R0_rect) : ordered_json("absent (identity)");
    kj["Tr_velo_to_cam"] = MatrixJson(k.Tr_velo_to_cam);
    if (k.Tr_imu_to_velo) kj["Tr_imu_to_velo"] = MatrixJson(*k.Tr_imu_to_velo);
    kj["camera_offset_m"] = Vec3Json(cam.K().inverse() * k.P[k.camera_index].col(3));
    j["kitti"] = kj;
  }
  return j;
}

// A text file of exactly 16 numbers (4 rows of 4, or one line) whose last row is 0 0 0 1.
bool ParseMatrix4(const std::string& text, Eigen::Matrix4d* T) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') return false;
    v.push_back(x);
    if (v.size() > 16) return false;
  }
  if (v.size() != 16) return false;
  for (int i = 0; i < 16; ++i) (*T)(i / 4, i % 4) = v[i];
  return std::isfinite(T->sum());
}

Result<ordered_json> DescribeTransform(const std::string& path, const Eigen::Matrix4d& T) {
  const Eigen::RowVector4d last = T.row(3);
  if ((last - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    return Result<ordered_json>::Error(path + ": a 4x4 matrix whose last row is not [0 0 0 1]; "
                                       "expected a rigid transform");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3 || R.determinant() <= 0)
    return Result<ordered_json>::Error(path + ": a 4x4 matrix whose 3x3 block is not a rotation "
                                       "(|R^T R - I| = " + std::to_string(ortho) + ")");
  ordered_json j;
  j["kind"] = "transform";
  j["format"] = "4x4 matrix (text)";
  const Pose p = Pose::FromMatrix(T);
  j["matrix_in_file"] = MatrixJson(T);
  j["transform"] = PoseJson(p);  // rotation made orthonormal
  j["orthonormality_error"] = ortho;
  const std::string stem = fs::path(path).stem().string();
  // small_gicp's T_target_source names a target_from_source transform.
  const size_t sep = stem.find('_', 2);
  if (stem.rfind("T_", 0) == 0 && sep != std::string::npos && stem.find('_', sep + 1) == std::string::npos) {
    const std::string a = stem.substr(2, sep - 2), b = stem.substr(sep + 1);
    j["convention"] = a + "_from_" + b + " (p_" + a + " = T * p_" + b + ")";
  }
  return j;
}

bool LooksLikeKittiCalib(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) return false;
    const std::string key = line.substr(start, colon - start);
    return key == "P0" || key == "P1" || key == "P2" || key == "P3" || key == "R0_rect" ||
           key == "Tr_velo_to_cam" || key == "Tr";
  }
  return false;
}

std::string UnknownTextReason(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::vector<std::string> tok;
    std::string w;
    while (words >> w) tok.push_back(w);
    if (tok.empty()) continue;
    static const char* kKittiClasses[] = {"Car",     "Van",  "Truck", "Pedestrian", "Person_sitting",
                                          "Cyclist", "Tram", "Misc",  "DontCare"};
    const bool kitti_label =
        tok.size() == 15 &&
        std::find_if(std::begin(kKittiClasses), std::end(kKittiClasses),
                     [&](const char* c) { return tok[0] == c; }) != std::end(kKittiClasses);
    if (kitti_label) return "it looks like KITTI object labels (label_2), which camloc does not read";
    return "first line starts with '" + tok[0] + "' (" + std::to_string(tok.size()) + " fields)";
  }
  return "no content";
}

Result<ordered_json> Describe(const std::string& path, int width, int height) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Result<ordered_json>::Error(path + ": no such file");
  if (fs::is_directory(path, ec))
    return Result<ordered_json>::Error(path + ": is a directory, expected a file");
  const std::string ext = Lower(fs::path(path).extension().string());
  Result<ordered_json> j = Result<ordered_json>::Error("");
  if (ext == ".pcd" || ext == ".ply" || ext == ".bin") {
    j = DescribePointCloud(path);
  } else if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" ||
             ext == ".bmp" || ext == ".pgm" || ext == ".ppm") {
    auto img = io::ReadImageUnchanged(path);
    CAMLOC_RETURN_IF_ERROR(img);
    ordered_json d;
    d["kind"] = "image";
    d["size"] = {img->cols, img->rows};
    d["channels"] = img->channels();
    d["depth_type"] = io::DepthName(img->depth());
    const bool depth_image = img->channels() == 1 && (img->depth() == CV_16U || img->depth() == CV_32F);
    if (depth_image) {
      d["content"] = img->depth() == CV_16U ? "depth, millimetres (0 = no return)"
                                            : "depth, metres (0 or non-finite = no return)";
      auto depth = io::ReadDepth(path);
      CAMLOC_RETURN_IF_ERROR(depth);
      double lo = std::numeric_limits<double>::max(), hi = 0;
      size_t valid = 0;
      for (int r = 0; r < depth->rows; ++r)
        for (int c = 0; c < depth->cols; ++c) {
          const float v = depth->at<float>(r, c);
          if (v > 0) {
            ++valid;
            lo = std::min<double>(lo, v);
            hi = std::max<double>(hi, v);
          }
        }
      d["valid_fraction"] = static_cast<double>(valid) / std::max<size_t>(1, depth->total());
      if (valid > 0) d["depth_range_m"] = {lo, hi};
    } else {
      d["content"] = img->channels() == 1 ? "grey" : img->channels() == 3 ? "colour (BGR)"
                                                   : img->channels() == 4 ? "colour with alpha"
                                                                          : "other";
    }
    j = d;
  } else if (ext == ".yaml" || ext == ".yml") {
    j = DescribeCalibration(path, width, height);
  } else {
    // Text: a KITTI calib.txt, a 4x4 transform, a trajectory, or something else.
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<ordered_json>::Error(path + ": cannot open");
    std::ostringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    if (text.find('\0') != std::string::npos)
      return Result<ordered_json>::Error(path + ": binary file of unknown format (expected .pcd, "
                                         ".ply, .bin, an image, or a text trajectory/calibration)");
    Eigen::Matrix4d T;
    if (LooksLikeKittiCalib(text)) {
      j = DescribeCalibration(path, width, height);
    } else if (ParseMatrix4(text, &T)) {
      j = DescribeTransform(path, T);
    } else {
      auto format = io::DetectTrajectoryFormat(path);
      if (!format.ok()) {
        if (text.find_first_not_of(" \t\r\n") == std::string::npos)
          return Result<ordered_json>::Error(path + ": empty file");
        return Result<ordered_json>::Error(path + ": unsupported text file: not a trajectory (TUM, "
                                           "KITTI, EuRoC), calibration or 4x4 transform; " +
                                           UnknownTextReason(text));
      }
      j = DescribeTrajectory(path);
    }
  }
  CAMLOC_RETURN_IF_ERROR(j);
  ordered_json out;
  out["path"] = path;
  out["file_bytes"] = fs::file_size(path, ec);
  for (auto& [k, v] : j->items()) out[k] = v;
  return out;
}

// ---- text output ------------------------------------------------------------------------

std::string Number(const ordered_json& v) {
  char buf[64];
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  std::snprintf(buf, sizeof buf, "%.9g", v.get<double>());
  return buf;
}

std::string Scalar(const ordered_json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return Number(v);
  return v.dump();
}

bool IsFlatArray(const ordered_json& v) {
  return v.is_array() && std::all_of(v.begin(), v.end(), [](const ordered_json& e) {
           return e.is_primitive();
         });
}

bool IsMatrix(const ordered_json& v) {
  return v.is_array() && !v.empty() &&
         std::all_of(v.begin(), v.end(), [](const ordered_json& e) { return IsFlatArray(e) && !e.empty(); });
}

void PrintText(const ordered_json& j, int indent) {
  const std::string pad(indent, ' ');
  for (const auto& [key, v] : j.items()) {
    std::string name = key;
    std::replace(name.begin(), name.end(), '_', ' ');
    if (v.is_object()) {
      std::printf("%s%s:\n", pad.c_str(), name.c_str());
      PrintText(v, indent + 2);
    } else if (IsMatrix(v)) {
      std::printf("%s%s:\n", pad.c_str(), name.c_str());
      for (const auto& row : v) {
        std::printf("%s  ", pad.c_str());
        for (const auto& e : row) std::printf(" %14s", Scalar(e).c_str());
        std::printf("\n");
      }
    } else if (IsFlatArray(v)) {
      std::string s;
      for (const auto& e : v) s += (s.empty() ? "" : " ") + Scalar(e);
      std::printf("%s%-22s %s\n", pad.c_str(), (name + ":").c_str(), s.c_str());
    } else {
      std::printf("%s%-22s %s\n", pad.c_str(), (name + ":").c_str(), Scalar(v).c_str());
    }
  }
}

struct InfoOptions {
  std::string path;
  bool json = false;
  int width = 0, height = 0;
};

CommandRegistrar registrar("info", 10, [](CLI::App& app) {
  auto opt = std::make_shared<InfoOptions>();
  app.description(
      "Describe a file: point cloud (.pcd, .ply, KITTI .bin), trajectory (TUM, KITTI, EuRoC), "
      "calibration (calib.yaml, KITTI calib.txt), 4x4 transform (text) or image");
  app.add_option("path", opt->path, "The file")->required();
  app.add_flag("--json", opt->json, "Machine-readable JSON instead of text");
  app.add_option("--width", opt->width,
                 "Image width for a KITTI calib.txt (default: from ../image_2/<id>.png if present)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--height", opt->height, "Image height for a KITTI calib.txt")
      ->check(CLI::NonNegativeNumber);
  return [opt]() {
    auto j = Describe(opt->path, opt->width, opt->height);
    if (!j.ok()) return Fail(j.message());
    if (opt->json) {
      std::printf("%s\n", j->dump(2).c_str());
    } else {
      PrintText(*j, 0);
    }
    return static_cast<int>(kExitOk);
  };
});

}  // namespace
}  // namespace camloc::cli
