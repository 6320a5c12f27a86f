#include "core/base/json_int.h"
#include "core/calib/calib_formats.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/enum_names.h"
#include "core/io/io_util.h"

namespace camloc::calib {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kIntrinsicSuffix = "-intrinsic.json";
constexpr const char* kExtrinsicSuffix = "-extrinsic.json";

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---- OpenCalib JSON ------------------------------------------------------------------

Result<json> ParseJsonFile(const std::string& path) {
  std::string text;
  CAMLOC_RETURN_IF_ERROR(io::internal::ReadFileToString(path, &text));
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    return Result<json>::Error(path + ": not valid JSON at byte " +
                               std::to_string(e.byte > 0 ? e.byte - 1 : 0) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. a number out of range
    return Result<json>::Error(path + ": not valid JSON: " + e.what());
  }
}

// The single top-level entry {"<name>": {...}} of an OpenCalib file.
Result<const json*> Entry(const std::string& path, const json& root) {
  if (!root.is_object() || root.size() != 1 || !root.begin().value().is_object())
    return Result<const json*>::Error(path + ": expected an OpenCalib file: one top-level key "
                                      "(\"<sensor>-intrinsic\" or \"<a>-to-<b>-extrinsic\") holding an object");
  return &root.begin().value();
}

Result<std::string> StringField(const std::string& where, const json& obj, const char* key) {
  if (!obj.contains(key) || !obj[key].is_string())
    return Result<std::string>::Error(where + ": key \"" + key + "\" missing or not a string");
  return obj[key].get<std::string>();
}

// An OpenCV-style matrix object {"rows", "cols", "data": [[...], ...] or [...]}.
Result<Eigen::MatrixXd> MatrixField(const std::string& where, const json& param, const char* key) {
  const std::string w = where + ": /param/" + key;
  if (!param.contains(key) || !param[key].is_object() || !param[key].contains("data"))
    return Result<Eigen::MatrixXd>::Error(w + ": missing, expected {\"rows\", \"cols\", \"data\"}");
  const json& m = param[key];
  const json& data = m["data"];
  if (!data.is_array()) return Result<Eigen::MatrixXd>::Error(w + "/data: expected an array");
  std::vector<double> values;
  int rows = 0, cols = -1;
  for (size_t i = 0; i < data.size(); ++i) {
    const json& e = data[i];
    if (e.is_array()) {
      if (cols >= 0 && cols != static_cast<int>(e.size()))
        return Result<Eigen::MatrixXd>::Error(w + "/data: rows of different lengths");
      cols = static_cast<int>(e.size());
      ++rows;
      for (size_t j = 0; j < e.size(); ++j) {
        if (!e[j].is_number())
          return Result<Eigen::MatrixXd>::Error(w + "/data/" + std::to_string(i) + "/" + std::to_string(j) +
                                                ": expected a number, found " + e[j].type_name());
        values.push_back(e[j].get<double>());
      }
    } else if (e.is_number()) {
      values.push_back(e.get<double>());
    } else {
      return Result<Eigen::MatrixXd>::Error(w + "/data/" + std::to_string(i) + ": expected a number or an array");
    }
  }
  int want_rows = rows > 0 ? rows : 1, want_cols = rows > 0 ? cols : static_cast<int>(values.size());
  if (m.contains("rows") && m.contains("cols")) {
    if (!m["rows"].is_number_integer() || !m["cols"].is_number_integer())
      return Result<Eigen::MatrixXd>::Error(w + ": rows and cols must be integers");
    const int r = JsonInt<int>(m["rows"]), c = JsonInt<int>(m["cols"]);
    if (r < 0 || c < 0 || static_cast<size_t>(r) * c != values.size())
      return Result<Eigen::MatrixXd>::Error(w + ": " + std::to_string(values.size()) + " values for a " +
                                            std::to_string(r) + "x" + std::to_string(c) + " matrix");
    want_rows = r;
    want_cols = c;
  }
  Eigen::MatrixXd out(want_rows, want_cols);
  for (int r = 0; r < want_rows; ++r)
    for (int c = 0; c < want_cols; ++c) {
      out(r, c) = values[static_cast<size_t>(r) * want_cols + c];
      if (!std::isfinite(out(r, c)))
        return Result<Eigen::MatrixXd>::Error(w + ": element (" + std::to_string(r) + ", " + std::to_string(c) +
                                              ") is not finite");
    }
  return out;
}

json MatrixJson(const Eigen::MatrixXd& m) {
  json data = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    data.push_back(row);
  }
  // type 6 is OpenCV's CV_64F, as OpenCalib writes it.
  return json{{"rows", m.rows()}, {"cols", m.cols()}, {"type", 6}, {"continuous", true}, {"data", data}};
}

struct Intrinsic {
  std::string camera;
  PinholeCamera K;
  bool size_known = false;
};

Result<Intrinsic> ReadIntrinsic(const std::string& path) {
  auto root = ParseJsonFile(path);
  CAMLOC_RETURN_IF_ERROR(root);
  auto entry = Entry(path, *root);
  CAMLOC_RETURN_IF_ERROR(entry);
  const json& e = **entry;
  const std::string where = path + ": \"" + root->begin().key() + "\"";
  auto name = StringField(where, e, "sensor_name");
  CAMLOC_RETURN_IF_ERROR(name);
  if (e.contains("param_type") && e["param_type"] != "intrinsic")
    return Result<Intrinsic>::Error(where + ": param_type is " + e["param_type"].dump() + ", expected \"intrinsic\"");
  if (!e.contains("param") || !e["param"].is_object())
    return Result<Intrinsic>::Error(where + ": key \"param\" missing or not an object");
  const json& p = e["param"];
  auto K = MatrixField(where, p, "cam_K");
  CAMLOC_RETURN_IF_ERROR(K);
  if (K->rows() != 3 || K->cols() != 3)
    return Result<Intrinsic>::Error(where + ": /param/cam_K is " + std::to_string(K->rows()) + "x" +
                                    std::to_string(K->cols()) + ", expected 3x3");
  const Eigen::Matrix3d k = *K;
  if (k(1, 0) != 0 || k(2, 0) != 0 || k(2, 1) != 0 || std::abs(k(2, 2) - 1) > 1e-9 ||
      std::abs(k(0, 1)) > 1e-9 * std::abs(k(0, 0)))
    return Result<Intrinsic>::Error(where + ": /param/cam_K: expected [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  Intrinsic in;
  in.camera = *name;
  int w = 0, h = 0;
  if (p.contains("img_dist_w") || p.contains("img_dist_h")) {
    if (!p.contains("img_dist_w") || !p.contains("img_dist_h") || !p["img_dist_w"].is_number_integer() ||
        !p["img_dist_h"].is_number_integer())
      return Result<Intrinsic>::Error(where + ": /param/img_dist_w and img_dist_h must both be integers");
    w = JsonInt<int>(p["img_dist_w"]);
    h = JsonInt<int>(p["img_dist_h"]);
    if (w <= 0 || h <= 0)
      return Result<Intrinsic>::Error(where + ": image size " + std::to_string(w) + "x" + std::to_string(h) +
                                      " must be positive");
    in.size_known = true;
  }
  in.K = PinholeCamera(k(0, 0), k(1, 1), k(0, 2), k(1, 2), w, h);
  if (p.contains("cam_dist")) {
    auto d = MatrixField(where, p, "cam_dist");
    CAMLOC_RETURN_IF_ERROR(d);
    const long n = d->size();
    if (n != 0 && n != 4 && n != 5 && n != 8)
      return Result<Intrinsic>::Error(where + ": /param/cam_dist has " + std::to_string(n) +
                                      " values, expected 4 or 5 (k1 k2 p1 p2 [k3])");
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(d->data(), n);
    if (n == 8 && v.tail<3>().cwiseAbs().maxCoeff() > 0)
      return Result<Intrinsic>::Error(where + ": /param/cam_dist: the rational model (k4 k5 k6) is not supported");
    if (n >= 4) {
      in.K.distortion.k1 = v(0);
      in.K.distortion.k2 = v(1);
      in.K.distortion.p1 = v(2);
      in.K.distortion.p2 = v(3);
      in.K.distortion.k3 = n > 4 ? v(4) : 0.0;
    }
  }
  // Check with a stand-in size when the file has none.
  PinholeCamera probe = in.K;
  if (!in.size_known) probe.width = probe.height = 1;
  const Status ok = probe.Check();
  if (!ok.ok()) return Result<Intrinsic>::Error(where + ": " + ok.message());
  return in;
}

struct Extrinsic {
  std::string from, to;  // sensor_name, target_sensor_name
  Pose to_from_from;     // maps points of `from` into `to`
};

Result<Extrinsic> ReadExtrinsic(const std::string& path) {
  auto root = ParseJsonFile(path);
  CAMLOC_RETURN_IF_ERROR(root);
  auto entry = Entry(path, *root);
  CAMLOC_RETURN_IF_ERROR(entry);
  const json& e = **entry;
  const std::string where = path + ": \"" + root->begin().key() + "\"";
  auto from = StringField(where, e, "sensor_name");
  CAMLOC_RETURN_IF_ERROR(from);
  auto to = StringField(where, e, "target_sensor_name");
  CAMLOC_RETURN_IF_ERROR(to);
  if (e.contains("param_type") && e["param_type"] != "extrinsic")
    return Result<Extrinsic>::Error(where + ": param_type is " + e["param_type"].dump() + ", expected \"extrinsic\"");
  if (!e.contains("param") || !e["param"].is_object())
    return Result<Extrinsic>::Error(where + ": key \"param\" missing or not an object");
  auto T = MatrixField(where, e["param"], "sensor_calib");
  CAMLOC_RETURN_IF_ERROR(T);
  if (T->rows() != 4 || T->cols() != 4)
    return Result<Extrinsic>::Error(where + ": /param/sensor_calib is " + std::to_string(T->rows()) + "x" +
                                    std::to_string(T->cols()) + ", expected 4x4");
  const Eigen::Matrix4d m = *T;
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    return Result<Extrinsic>::Error(where + ": /param/sensor_calib: last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-3 || R.determinant() <= 0)
    return Result<Extrinsic>::Error(where + ": /param/sensor_calib: the 3x3 block is not a rotation (|R^T R - I| = " +
                                    std::to_string(ortho) + ")");
  return Extrinsic{*from, *to, Pose::FromMatrix(m)};
}

std::vector<std::string> FilesEndingWith(const fs::path& dir, const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file() && EndsWith(e.path().filename().string(), suffix)) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The extrinsic in `dir` that relates `camera` to another sensor.
Result<std::string> FindExtrinsicFor(const fs::path& dir, const std::string& camera, const std::string& origin) {
  std::vector<std::string> hits;
  for (const auto& f : FilesEndingWith(dir, kExtrinsicSuffix)) {
    const std::string name = fs::path(f).filename().string();
    if (EndsWith(name, "-to-" + camera + kExtrinsicSuffix) || name.rfind(camera + "-to-", 0) == 0) hits.push_back(f);
  }
  if (hits.empty())
    return Result<std::string>::Error(origin + ": no OpenCalib extrinsic for camera '" + camera + "' beside it (expected " +
                                      (dir / ("<lidar>-to-" + camera + kExtrinsicSuffix)).string() + ")");
  // Prefer "<lidar>-to-<camera>" files.
  std::stable_sort(hits.begin(), hits.end(), [&](const std::string& a, const std::string& b) {
    return EndsWith(a, "-to-" + camera + kExtrinsicSuffix) > EndsWith(b, "-to-" + camera + kExtrinsicSuffix);
  });
  if (hits.size() > 1 && EndsWith(hits[1], "-to-" + camera + kExtrinsicSuffix))
    return Result<std::string>::Error(origin + ": several extrinsics for camera '" + camera + "': " + hits[0] +
                                      ", " + hits[1] + "; pass the pair explicitly");
  return hits[0];
}

// ---- KITTI writer ------------------------------------------------------------------------

void AppendRow(std::string* out, const char* name, const double* v, int n) {
  *out += name;
  *out += ":";
  char buf[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, " %.12e", v[i]);
    *out += buf;
  }
  *out += "\n";
}

void AppendMatrix(std::string* out, const char* name, const Eigen::MatrixXd& m) {
  std::vector<double> v;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  AppendRow(out, name, v.data(), static_cast<int>(v.size()));
}

Status WriteText(const std::string& path, const std::string& text) {
  return io::internal::WriteFileAtomic(path, [&](std::ostream& out) {
    out << text;
    return Status::Ok();
  });
}

Status WriteKitti(const std::string& path, const RigCalibration& rig) {
  const PinholeCamera& cam = rig.calib.camera;
  if (!cam.distortion.IsZero())
    return Status::Error(path + ": not written: KITTI calib.txt holds rectified (distortion-free) projections, "
                         "and this camera has distortion " + cam.ToString());
  const Eigen::Matrix3d K = cam.K();
  const Eigen::Matrix4d C = rig.calib.camera_from_lidar.Matrix();
  io::Calibration::Kitti k;
  if (rig.calib.kitti) {
    k = *rig.calib.kitti;
    const int i = k.camera_index;
    const Eigen::Vector3d t = k.P[i].leftCols<3>().inverse() * k.P[i].col(3);  // camera offset, metres
    k.P[i].leftCols<3>() = K;
    k.P[i].col(3) = K * t;
    // The file's own Tr when the extrinsic is the one read, else solved from
    // camera_from_lidar = [I | t] * R0_rect * Tr.
    const Pose read_back = Pose::FromMatrix([&] {
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      T.topRows<3>() = rig.calib.kitti->camera_from_velodyne_exact;
      return T;
    }());
    const PoseError same = ComputePoseError(rig.calib.camera_from_lidar, read_back);
    if (!(same.trans_m < 1e-9 && same.rot_rad < 1e-9)) {
      Eigen::Matrix4d offset = Eigen::Matrix4d::Identity();
      offset.topRightCorner<3, 1>() = t;
      Eigen::Matrix4d R0 = Eigen::Matrix4d::Identity();
      R0.topLeftCorner<3, 3>() = k.R0_rect;
      const Eigen::Matrix4d Tr = R0.inverse() * offset.inverse() * C;
      k.Tr_velo_to_cam = Tr.topRows<3>();
    }
  } else {
    Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
    P.leftCols<3>() = K;
    for (auto& p : k.P) p = P;
    k.R0_rect = Eigen::Matrix3d::Identity();
    k.Tr_velo_to_cam = C.topRows<3>();
  }
  std::string text;
  for (int i = 0; i < 4; ++i) AppendMatrix(&text, ("P" + std::to_string(i)).c_str(), k.P[i]);
  AppendMatrix(&text, "R0_rect", k.R0_rect);
  AppendMatrix(&text, "Tr_velo_to_cam", k.Tr_velo_to_cam);
  if (k.Tr_imu_to_velo) AppendMatrix(&text, "Tr_imu_to_velo", *k.Tr_imu_to_velo);
  return WriteText(path, text);
}

Status WriteOpenCalib(const std::string& path, const RigCalibration& rig, std::vector<std::string>* written) {
  std::string cam = rig.camera_name;
  // "<name>-intrinsic.json" names the camera, so that the file name and its key agree.
  const std::string file = fs::path(path).filename().string();
  if (EndsWith(file, kIntrinsicSuffix) && file.size() > std::strlen(kIntrinsicSuffix))
    cam = file.substr(0, file.size() - std::strlen(kIntrinsicSuffix));
  const std::string& lidar = rig.lidar_name;
  if (cam.empty() || lidar.empty() || cam == lidar)
    return Status::Error(path + ": not written: OpenCalib needs distinct camera and lidar names");
  std::error_code ec;
  fs::path intrinsic_path = path;
  if (fs::is_directory(path, ec)) intrinsic_path = fs::path(path) / (cam + kIntrinsicSuffix);
  const fs::path dir = intrinsic_path.has_parent_path() ? intrinsic_path.parent_path() : fs::path(".");
  const fs::path extrinsic_path = dir / (lidar + "-to-" + cam + kExtrinsicSuffix);

  const PinholeCamera& c = rig.calib.camera;
  json param;
  if (rig.calib.size_known && c.width > 0 && c.height > 0) {
    param["img_dist_w"] = c.width;
    param["img_dist_h"] = c.height;
  }
  param["cam_K"] = MatrixJson(c.K());
  Eigen::MatrixXd dist(1, 5);
  dist << c.distortion.k1, c.distortion.k2, c.distortion.p1, c.distortion.p2, c.distortion.k3;
  param["cam_dist"] = MatrixJson(dist);
  json intrinsic = {{cam + "-intrinsic",
                     {{"sensor_name", cam},
                      {"target_sensor_name", cam},
                      {"device_type", "camera"},
                      {"param_type", "intrinsic"},
                      {"param", param}}}};
  json extrinsic = {{lidar + "-to-" + cam + "-extrinsic",
                     {{"sensor_name", lidar},
                      {"target_sensor_name", cam},
                      {"device_type", "relational"},
                      {"param_type", "extrinsic"},
                      {"param", {{"time_lag", 0}, {"sensor_calib", MatrixJson(rig.calib.camera_from_lidar.Matrix())}}}}}};
  CAMLOC_RETURN_IF_ERROR(WriteText(intrinsic_path.string(), intrinsic.dump(4) + "\n"));
  CAMLOC_RETURN_IF_ERROR(WriteText(extrinsic_path.string(), extrinsic.dump(4) + "\n"));
  if (written) *written = {intrinsic_path.string(), extrinsic_path.string()};
  return Status::Ok();
}

}  // namespace

constexpr EnumName<CalibFormat> kCalibFormatNames[] = {
    {CalibFormat::kCamlocYaml, "yaml"},   {CalibFormat::kKitti, "kitti"},
    {CalibFormat::kOpenCalib, "opencalib"}, {CalibFormat::kCamlocYaml, "camloc"},
    {CalibFormat::kCamlocYaml, "camloc-yaml"}, {CalibFormat::kOpenCalib, "json"}};

const char* ToString(CalibFormat format) { return NameOf(kCalibFormatNames, format); }

Result<CalibFormat> ParseCalibFormat(const std::string& name) {
  return ParseName(kCalibFormatNames, name, "calibration format", NameCase::kIgnore);
}

CalibFormat FormatForPath(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".yaml" || ext == ".yml") return CalibFormat::kCamlocYaml;
  if (ext == ".json") return CalibFormat::kOpenCalib;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return CalibFormat::kOpenCalib;
  return CalibFormat::kKitti;
}

Result<RigCalibration> ReadOpenCalib(const std::string& intrinsic_json, const std::string& extrinsic_json) {
  auto in = ReadIntrinsic(intrinsic_json);
  CAMLOC_RETURN_IF_ERROR(in);
  auto ex = ReadExtrinsic(extrinsic_json);
  CAMLOC_RETURN_IF_ERROR(ex);
  RigCalibration rig;
  rig.format = CalibFormat::kOpenCalib;
  rig.files = {intrinsic_json, extrinsic_json};
  rig.camera_name = in->camera;
  rig.calib.format = "opencalib";
  rig.calib.camera = in->K;
  rig.calib.size_known = in->size_known;
  if (ex->to == in->camera) {
    rig.lidar_name = ex->from;
    rig.calib.camera_from_lidar = ex->to_from_from;
  } else if (ex->from == in->camera) {
    rig.lidar_name = ex->to;
    rig.calib.camera_from_lidar = ex->to_from_from.Inverse();
  } else {
    return Result<RigCalibration>::Error(extrinsic_json + ": relates '" + ex->from + "' to '" + ex->to +
                                         "', neither is the camera '" + in->camera + "' of " + intrinsic_json);
  }
  return rig;
}

Result<RigCalibration> ReadRigCalibration(const std::string& path, int kitti_camera) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const auto intrinsics = FilesEndingWith(path, kIntrinsicSuffix);
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const auto& in : intrinsics) {
      auto i = ReadIntrinsic(in);
      if (!i.ok()) continue;
      auto e = FindExtrinsicFor(path, i->camera, in);
      if (e.ok()) pairs.emplace_back(in, *e);
    }
    if (pairs.empty())
      return Result<RigCalibration>::Error(path + ": no OpenCalib pair (<camera>-intrinsic.json with a "
                                           "<lidar>-to-<camera>-extrinsic.json) in this folder");
    if (pairs.size() > 1)
      return Result<RigCalibration>::Error(path + ": several cameras (" + pairs[0].first + ", " + pairs[1].first +
                                           "); name the intrinsic file");
    return ReadOpenCalib(pairs[0].first, pairs[0].second);
  }
  const std::string name = fs::path(path).filename().string();
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".json") {
    const fs::path dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
    if (EndsWith(name, kExtrinsicSuffix)) {
      auto ex = ReadExtrinsic(path);
      CAMLOC_RETURN_IF_ERROR(ex);
      for (const std::string& cam : {ex->to, ex->from}) {
        const fs::path in = dir / (cam + kIntrinsicSuffix);
        if (fs::exists(in, ec)) return ReadOpenCalib(in.string(), path);
      }
      return Result<RigCalibration>::Error(path + ": no intrinsic file beside it (expected " +
                                           (dir / (ex->to + kIntrinsicSuffix)).string() + ")");
    }
    auto in = ReadIntrinsic(path);
    CAMLOC_RETURN_IF_ERROR(in);
    auto ex = FindExtrinsicFor(dir, in->camera, path);
    CAMLOC_RETURN_IF_ERROR(ex);
    return ReadOpenCalib(path, *ex);
  }
  RigCalibration rig;
  if (ext == ".yaml" || ext == ".yml") {
    auto c = io::ReadCalibrationYaml(path);
    CAMLOC_RETURN_IF_ERROR(c);
    rig.calib = std::move(*c);
    rig.format = CalibFormat::kCamlocYaml;
  } else {
    std::string head;
    CAMLOC_RETURN_IF_ERROR(io::internal::ReadFileToString(path, &head));
    if (head.rfind("%YAML", 0) == 0) {
      auto c = io::ReadCalibrationYaml(path);
      CAMLOC_RETURN_IF_ERROR(c);
      rig.calib = std::move(*c);
      rig.format = CalibFormat::kCamlocYaml;
    } else {
      auto c = io::ReadKittiCalibration(path, kitti_camera);
      CAMLOC_RETURN_IF_ERROR(c);
      rig.calib = std::move(*c);
      rig.format = CalibFormat::kKitti;
    }
  }
  rig.files = {path};
  return rig;
}

Status WriteRigCalibration(const std::string& path, const RigCalibration& rig, CalibFormat format,
                           std::vector<std::string>* written) {
  if (written) written->clear();
  switch (format) {
    case CalibFormat::kCamlocYaml: {
      if (!rig.calib.size_known || rig.calib.camera.width <= 0)
        return Status::Error(path + ": not written: the image size is unknown (a KITTI file has none); "
                             "give the image so that its size can be checked and used");
      CAMLOC_RETURN_IF_ERROR(io::WriteCalibrationYaml(path, rig.calib));
      if (written) *written = {path};
      return Status::Ok();
    }
    case CalibFormat::kKitti: {
      CAMLOC_RETURN_IF_ERROR(WriteKitti(path, rig));
      if (written) *written = {path};
      return Status::Ok();
    }
    case CalibFormat::kOpenCalib: return WriteOpenCalib(path, rig, written);
  }
  return Status::Error("unknown format");
}

Status CheckImageSize(const RigCalibration& rig, int w, int h, const std::string& image_name) {
  const PinholeCamera& c = rig.calib.camera;
  const std::string source = rig.files.empty() ? std::string("the calibration") : "calibration " + rig.files[0];
  std::ostringstream s;
  if (w <= 0 || h <= 0) {
    s << image_name << ": image size " << w << "x" << h << " is not positive";
    return Status::Error(s.str());
  }
  if (rig.calib.size_known && c.width > 0 && (c.width != w || c.height != h)) {
    s << source << " is for " << c.width << "x" << c.height << " images, " << image_name << " is " << w << "x" << h
      << ": its intrinsics do not fit (a resized or cropped image, or another camera's calibration)";
    return Status::Error(s.str());
  }
  if (c.cx < -0.5 || c.cy < -0.5 || c.cx > w - 0.5 || c.cy > h - 0.5) {
    s << source << ": principal point (" << c.cx << ", " << c.cy << ") lies outside " << image_name << " (" << w
      << "x" << h << "): the intrinsics belong to another image size";
    return Status::Error(s.str());
  }
  if (!rig.calib.size_known) {
    const double dx = std::abs(c.cx - (w - 1) / 2.0) / w, dy = std::abs(c.cy - (h - 1) / 2.0) / h;
    if (dx > 0.2 || dy > 0.2) {
      s << source << " has no image size and its principal point (" << c.cx << ", " << c.cy << ") is far from the centre of "
        << image_name << " (" << w << "x" << h << "): it suggests images of about " << std::lround(2 * c.cx + 1) << "x"
        << std::lround(2 * c.cy + 1);
      return Status::Error(s.str());
    }
  }
  return Status::Ok();
}

Status ApplyImageSize(RigCalibration* rig, int w, int h, const std::string& image_name) {
  CAMLOC_RETURN_IF_ERROR(CheckImageSize(*rig, w, h, image_name));
  rig->calib.camera.width = w;
  rig->calib.camera.height = h;
  rig->calib.size_known = true;
  return Status::Ok();
}

}  // namespace camloc::calib
