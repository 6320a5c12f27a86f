// fuzz_make_seeds OUT_DIR [REAL_DATA_DIR]: writes a seed corpus for the fuzz targets into
// OUT_DIR/<target>/ with camloc's own writers, so that seeds follow the formats exactly
// (splits.json seeds live in fuzz/seeds/splits/), and, when REAL_DATA_DIR is given, small
// excerpts of the real recordings there (a couple of hundred points of each scan in every
// PCD encoding, PLY and KITTI .bin; the KITTI calib files). Excerpts of real data are made
// at fuzz time and never stored in the repository.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/annotate/annotation_json.h"
#include "core/calib/calib_formats.h"
#include "core/io/calibration_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/localize/trace_io.h"
#include "core/model/model_config.h"

namespace fs = std::filesystem;
using namespace camloc;

namespace {

std::string g_out;
int g_failures = 0;

std::string Dir(const std::string& target) {
  const fs::path d = fs::path(g_out) / target;
  fs::create_directories(d);
  return d.string();
}

void Expect(const Status& s, const std::string& what) {
  if (!s.ok()) {
    std::fprintf(stderr, "make_seeds: %s: %s\n", what.c_str(), s.message().c_str());
    ++g_failures;
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) {
    std::fprintf(stderr, "make_seeds: cannot write %s\n", path.c_str());
    ++g_failures;
  }
}

Trajectory SmallTrajectory() {
  Trajectory t;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(0.2, 0.3, 0.9).normalized()));
    t.Add(1.5 + 0.1 * i, Pose(q, Eigen::Vector3d(0.5 * i, -0.25 * i, 1.0 + 0.01 * i)));
  }
  return t;
}

io::Calibration SmallCalibration() {
  io::Calibration c;
  c.camera = PinholeCamera(718.856, 718.856, 607.1928, 185.2157, 1242, 375, Distortion{-0.1, 0.01, 0.001, -0.002, 0});
  c.camera_from_lidar = Pose(Eigen::Quaterniond(0.5, -0.5, 0.5, -0.5), Eigen::Vector3d(0.06, -0.08, -0.27));
  c.camera_from_vehicle = Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, -1.5, 0));
  return c;
}

void TrajectorySeeds() {
  const Trajectory t = SmallTrajectory();
  Expect(io::WriteTrajectory(Dir("trajectory_tum") + "/small.tum", t, io::TrajectoryFormat::kTum), "tum");
  Expect(io::WriteTrajectory(Dir("trajectory_euroc") + "/small.csv", t, io::TrajectoryFormat::kEuroc), "euroc");
  const std::string kitti = Dir("trajectory_kitti") + "/small.kitti";
  Expect(io::WriteTrajectory(kitti, t, io::TrajectoryFormat::kKitti), "kitti");
  std::string times;
  for (double s : t.stamps) times += std::to_string(s) + "\n";
  WriteFile(Dir("trajectory_kitti") + "/with_times.kitti", ReadFile(kitti) + "\n----\n" + times);
  WriteFile(Dir("trajectory_tum") + "/comments.tum",
            "# timestamp tx ty tz qx qy qz qw\n\n0.0 0 0 0 0 0 0 1\r\n0.1 1e-3 -2.5E+1 3 0 0 0.7071068 0.7071068\n");
}

void CalibrationSeeds() {
  io::Calibration c = SmallCalibration();
  Expect(io::WriteCalibrationYaml(Dir("calib_yaml") + "/full.yaml", c), "calib yaml");
  c.camera.distortion = Distortion{};
  c.camera_from_vehicle.reset();
  Expect(io::WriteCalibrationYaml(Dir("calib_yaml") + "/plain.yaml", c), "calib yaml");

  calib::RigCalibration rig;
  rig.calib = SmallCalibration();
  rig.calib.camera_from_vehicle.reset();
  const std::string tmp = (fs::path(g_out) / "tmp-opencalib").string();
  fs::create_directories(tmp);
  std::vector<std::string> written;
  Expect(calib::WriteRigCalibration(tmp, rig, calib::CalibFormat::kOpenCalib, &written), "opencalib");
  if (written.size() == 2)
    WriteFile(Dir("calib_opencalib") + "/pair.json", ReadFile(written[0]) + "\n----\n" + ReadFile(written[1]));
  rig.calib.camera.distortion = Distortion{};
  const std::string kitti_txt = tmp + "/calib.txt";
  Expect(calib::WriteRigCalibration(kitti_txt, rig, calib::CalibFormat::kKitti), "kitti calib");
  WriteFile(Dir("calib_kitti") + "/written.txt", std::string(1, '\x02') + ReadFile(kitti_txt));
  fs::remove_all(tmp);
}

void JsonSeeds() {
  annotate::AnnotationSet set;
  annotate::FrameAnnotation a;
  a.frame = 3;
  a.tags = {set.tags().empty() ? std::string("occlusion") : set.tags().front()};
  a.severity = annotate::kSeverityMedium;
  a.note = "bus \"passing\"";
  a.bookmark = true;
  set.Put(a);
  a.frame = 17;
  a.tags.clear();
  a.note = "";
  a.severity = annotate::kSeverityHigh;
  set.Put(a);
  set.SetDismissed(5, true);
  WriteFile(Dir("annotations") + "/small.json", annotate::AnnotationsToJson(set));
  WriteFile(Dir("annotations") + "/minimal.json",
            "{\"version\": 1, \"frames\": [{\"frame\": 0, \"severity\": \"low\"}]}\n");

  model::ModelConfig config;
  config.training_data = "G0 T0..T2, perturbation 1 m / 10 deg";
  WriteFile(Dir("model_config") + "/enforcenet.json", model::ModelConfigToJson(config));
  config.arch = model::Architecture::kPoseRegression;
  config.input_width = 320;
  config.input_height = 240;
  WriteFile(Dir("model_config") + "/poseregression.json", model::ModelConfigToJson(config));

  WriteFile(Dir("dataset_meta") + "/small.json",
            "{\"index\": 0, \"width_m\": 40.0, \"depth_m\": 30.0, \"height_m\": 3.0, \"seed\": 7,\n"
            " \"map\": {\"points\": 1000, \"file\": \"map.pcd\"}}\n----\n"
            "{\"frames\": 12, \"image_width\": 320, \"image_height\": 240, \"time\": 1,\n"
            " \"trajectory\": 0, \"mounting\": 0}\n");

  localize::FrameTrace ft;
  ft.frame = 12;
  ft.stamp_s = 1.2;
  ft.result.method = "enforcenet";
  ft.result.initial = Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3));
  localize::IterationTrace it;
  it.pose_before = ft.result.initial;
  localize::CandidateTrace cand;
  cand.world_from_camera = it.pose_before;
  cand.value = -0.2;
  it.candidates = {cand, cand};
  it.chosen = 1;
  it.pose_after = Pose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1.1, 2, 3));
  it.value = -0.05;
  ft.result.iterations = {it};
  ft.result.world_from_camera = it.pose_after;
  ft.result.value = -0.05;
  ft.result.stop_reason = localize::StopReason::kConverged;
  ft.result.evaluations = 2;
  localize::FrameTrace nmi = ft;
  nmi.frame = 13;
  nmi.result.method = "nmi";
  nmi.result.value = localize::kNoValue;  // written as null
  nmi.result.iterations.clear();
  nmi.result.world_from_camera = nmi.result.initial;
  WriteFile(Dir("trace") + "/two_frames.json", localize::TraceToJson({ft, nmi}));
}

PointCloud SyntheticCloud() {
  PointCloud c;
  for (int i = 0; i < 24; ++i) {
    c.xyz.emplace_back(0.5f * i, -0.25f * (i % 5), 1.5f + 0.01f * i);
    c.intensity.push_back(0.04f * i);
  }
  return c;
}

// A PLY excerpt of `cloud`: binary little endian, the property names of the real file.
std::string PlyOf(const PointCloud& c, const std::string& intensity_name, bool ascii) {
  std::ostringstream s;
  s << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
    << "comment excerpt for fuzzing\nelement vertex " << c.size() << "\n"
    << "property float x\nproperty float y\nproperty float z\nproperty float " << intensity_name
    << "\nend_header\n";
  for (size_t i = 0; i < c.size(); ++i) {
    const float v[4] = {c.xyz[i].x(), c.xyz[i].y(), c.xyz[i].z(), c.intensity.empty() ? 0.f : c.intensity[i]};
    if (ascii) {
      s << v[0] << " " << v[1] << " " << v[2] << " " << v[3] << "\n";
    } else {
      s.write(reinterpret_cast<const char*>(v), sizeof v);
    }
  }
  return s.str();
}

void CloudSeeds(const PointCloud& cloud, const std::string& stem) {
  Expect(io::WritePcd(Dir("pcd") + "/" + stem + "-ascii.pcd", cloud, io::PcdEncoding::kAscii), "pcd ascii");
  Expect(io::WritePcd(Dir("pcd") + "/" + stem + "-binary.pcd", cloud, io::PcdEncoding::kBinary), "pcd binary");
  Expect(io::WritePcd(Dir("pcd") + "/" + stem + "-compressed.pcd", cloud, io::PcdEncoding::kBinaryCompressed),
         "pcd compressed");
  Expect(io::WriteKittiBin(Dir("kitti_bin") + "/" + stem + ".bin", cloud), "kitti bin");
  WriteFile(Dir("ply") + "/" + stem + "-binary.ply", PlyOf(cloud, "scalar_intensity", false));
  WriteFile(Dir("ply") + "/" + stem + "-ascii.ply", PlyOf(cloud, "intensity", true));
}

// Every `step`-th point of a real scan, at most `max_points`.
PointCloud Excerpt(const PointCloud& full, size_t max_points) {
  PointCloud c;
  const size_t step = std::max<size_t>(1, full.size() / max_points);
  for (size_t i = 0; i < full.size() && c.size() < max_points; i += step) {
    c.xyz.push_back(full.xyz[i]);
    if (!full.intensity.empty()) c.intensity.push_back(full.intensity[i]);
  }
  return c;
}

void RealSeeds(const std::string& real) {
  const char* clouds[] = {"velodyne_pcd/251370668.pcd", "ply_pair/target.ply", "kitti_object/velodyne/000001.bin"};
  for (const char* rel : clouds) {
    const std::string path = real + "/" + rel;
    auto cloud = io::ReadPointCloud(path);
    if (!cloud.ok()) {
      Expect(cloud.status(), path);
      continue;
    }
    CloudSeeds(Excerpt(*cloud, 200), "real-" + fs::path(rel).stem().string());
  }
  for (const auto& e : fs::directory_iterator(real + "/kitti_object/calib"))
    WriteFile(Dir("calib_kitti") + "/real-" + e.path().filename().string(), std::string(1, '\x06') + ReadFile(e.path()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fuzz_make_seeds OUT_DIR [REAL_DATA_DIR]\n");
    return 2;
  }
  g_out = argv[1];
  fs::create_directories(g_out);
  TrajectorySeeds();
  CalibrationSeeds();
  JsonSeeds();
  CloudSeeds(SyntheticCloud(), "synthetic");
  if (argc > 2) RealSeeds(argv[2]);
  if (g_failures) return 1;
  std::printf("fuzz_make_seeds: seeds written to %s\n", g_out.c_str());
  return 0;
}
