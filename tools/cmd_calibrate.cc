// `camloc-cli calibrate`: refine a camera-LiDAR extrinsic by maximising the alignment of one
// scan with one image (NMI of grey level and LiDAR intensity, or edge alignment), and
// convert calibrations between camloc YAML, KITTI calib.txt and OpenCalib JSON.
//
// With --perturb "dx dy dz droll dpitch dyaw" (metres, degrees; a camera-frame correction,
// see core/calib/extrinsic_editor.h) the given calibration is taken as ground truth: the
// refinement starts from the perturbed extrinsic and the report gives initial_error and
// final_error against it. With --seed the perturbation keeps the length of (dx, dy, dz)
// and the angle of (droll, dpitch, dyaw) but takes a random direction for each.
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "core/base/progress.h"
#include "core/calib/alignment_score.h"
#include "core/calib/calib_formats.h"
#include "core/calib/refine.h"
#include "core/io/image_io.h"
#include "core/io/io_util.h"
#include "core/io/point_cloud_io.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

using nlohmann::ordered_json;

struct Options {
  std::string image, scan, calib, out, out_format, json;
  std::string perturb;
  int64_t seed = -1;
  int kitti_camera = 2;
  std::string method = "nmi";
  int max_evaluations = 400;
  int64_t max_points = 0;
  double scale = 1.0;
  double blur = 1.0;
  double coarse_scale = 0.5;
  bool rotation_only = false;
  bool quiet = false;
};

ordered_json MatrixJson(const Eigen::Matrix4d& m) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

ordered_json CorrectionJson(const calib::Correction& c) {
  return {{"x_m", c.values(0)},      {"y_m", c.values(1)},       {"z_m", c.values(2)},
          {"roll_deg", c.values(3)}, {"pitch_deg", c.values(4)}, {"yaw_deg", c.values(5)}};
}

ordered_json ErrorJson(const calib::ExtrinsicError& e) { return {{"trans_m", e.trans_m}, {"rot_deg", e.rot_deg}}; }

Result<calib::Correction> ParsePerturb(const std::string& text) {
  std::istringstream in(text);
  calib::Correction c;
  for (int i = 0; i < 6; ++i)
    if (!(in >> c.values(i)) || !std::isfinite(c.values(i)))
      return Result<calib::Correction>::Error("--perturb: expected six numbers \"dx dy dz droll dpitch dyaw\" "
                                              "(metres, degrees), got '" + text + "'");
  std::string rest;
  if (in >> rest) return Result<calib::Correction>::Error("--perturb: more than six values in '" + text + "'");
  return c;
}

int Convert(const Options& o) {
  auto rig = calib::ReadRigCalibration(o.calib, o.kitti_camera);
  if (!rig.ok()) return Fail(rig.message());
  calib::CalibFormat format = calib::FormatForPath(o.out);
  if (!o.out_format.empty()) {
    auto f = calib::ParseCalibFormat(o.out_format);
    if (!f.ok()) return Fail(f.message());
    format = *f;
  }
  std::vector<std::string> written;
  const Status st = calib::WriteRigCalibration(o.out, *rig, format, &written);
  if (!st.ok()) return Fail(st.message());
  for (const auto& w : written) std::printf("wrote %s (%s)\n", w.c_str(), calib::ToString(format));
  return kExitOk;
}

int Run(const Options& o) {
  if (o.image.empty() && o.scan.empty()) return Convert(o);
  if (o.image.empty() || o.scan.empty()) return Fail("calibrate: give both --image and --scan (or neither, to convert)");
  auto method = calib::ParseScoreMethod(o.method);
  if (!method.ok()) return Fail(method.message());
  auto rig = calib::ReadRigCalibration(o.calib, o.kitti_camera);
  if (!rig.ok()) return Fail(rig.message());
  auto image = io::ReadColorImage(o.image);
  if (!image.ok()) return Fail(image.message());
  const Status size_ok = calib::ApplyImageSize(&*rig, image->cols, image->rows, o.image);
  if (!size_ok.ok()) return Fail(size_ok.message());
  auto scan = io::ReadPointCloud(o.scan);
  if (!scan.ok()) return Fail(scan.message());

  const Pose given = rig->camera_from_lidar();
  Pose start = given;
  std::optional<calib::Correction> perturbation;
  if (!o.perturb.empty()) {
    auto p = ParsePerturb(o.perturb);
    if (!p.ok()) return Fail(p.message());
    if (o.seed >= 0) {
      std::mt19937_64 rng(static_cast<uint64_t>(o.seed));
      const double t = p->values.head<3>().norm();
      const double r = RadToDeg(RotationAngle(QuaternionFromRollPitchYaw(
          DegToRad(p->values(3)), DegToRad(p->values(4)), DegToRad(p->values(5)))));
      *p = calib::RandomCorrection(t, r, rng);
    }
    perturbation = *p;
    start = calib::ApplyCorrection(given, *p);
  }

  calib::ScoreOptions so;
  so.method = *method;
  so.max_points = o.max_points;
  so.image_scale = o.scale;
  so.image_blur_sigma_px = o.blur;
  calib::RefineOptions ro;
  ro.max_evaluations = o.max_evaluations;
  ro.coarse_scale = o.coarse_scale;
  ro.refine_translation = !o.rotation_only;
  ConsoleProgress progress(nullptr, 0.5, !o.quiet && ::isatty(2));
  auto res = calib::RefineExtrinsic(*image, *scan, rig->camera(), so, start, ro, &progress);
  progress.Finish();
  if (!res.ok()) return Fail(res.message());

  calib::RigCalibration refined = *rig;
  refined.calib.camera_from_lidar = res->refined;
  std::vector<std::string> written;
  if (!o.out.empty()) {
    calib::CalibFormat format = calib::FormatForPath(o.out);
    if (!o.out_format.empty()) {
      auto f = calib::ParseCalibFormat(o.out_format);
      if (!f.ok()) return Fail(f.message());
      format = *f;
    }
    const Status st = calib::WriteRigCalibration(o.out, refined, format, &written);
    if (!st.ok()) return Fail(st.message());
  }

  ordered_json j;
  j["image"] = o.image;
  j["scan"] = o.scan;
  j["calib"] = o.calib;
  j["calib_format"] = calib::ToString(rig->format);
  j["method"] = calib::ToString(*method);
  j["scan_points"] = scan->size();
  if (perturbation) {
    j["perturbation"] = CorrectionJson(*perturbation);
    if (o.seed >= 0) j["seed"] = o.seed;
  }
  j["initial_extrinsic"] = MatrixJson(res->initial.Matrix());
  j["refined_extrinsic"] = MatrixJson(res->refined.Matrix());
  j["score_before"] = res->score_before;
  j["score_after"] = res->score_after;
  j["change"] = CorrectionJson(res->change);
  j["change_size"] = ErrorJson(res->change_size);
  if (perturbation) {
    j["initial_error"] = ErrorJson(calib::CompareExtrinsics(res->initial, given));
    j["final_error"] = ErrorJson(calib::CompareExtrinsics(res->refined, given));
  }
  j["evaluations"] = res->evaluations;
  j["converged"] = res->converged;
  j["cancelled"] = res->cancelled;
  j["seconds"] = res->seconds;
  j["written"] = written;

  std::printf("score %s: %.5f -> %.5f (%d evaluations, %.2f s)\n", calib::ToString(*method), res->score_before,
              res->score_after, res->evaluations, res->seconds);
  std::printf("change: %.4f m, %.3f deg\n", res->change_size.trans_m, res->change_size.rot_deg);
  if (perturbation) {
    const auto e0 = calib::CompareExtrinsics(res->initial, given), e1 = calib::CompareExtrinsics(res->refined, given);
    std::printf("error vs given calibration: %.4f m, %.3f deg -> %.4f m, %.3f deg\n", e0.trans_m, e0.rot_deg,
                e1.trans_m, e1.rot_deg);
  }
  for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  if (!o.json.empty()) {
    const Status st = io::internal::WriteFileAtomic(o.json, [&](std::ostream& out) {
      out << j.dump(2) << "\n";
      return Status::Ok();
    });
    if (!st.ok()) return Fail(st.message());
  }
  return res->cancelled ? kExitInterrupted : kExitOk;
}

CommandRegistrar registrar("calibrate", 80, [](CLI::App& app) {
  app.description(
      "Refine the camera_from_lidar extrinsic of a calibration on one image and one scan "
      "(Nelder-Mead on NMI or edge alignment), or convert a calibration (give --calib and --out only). "
      "Formats: camloc YAML (.yaml), KITTI calib.txt (.txt), OpenCalib JSON (.json or a folder).");
  auto o = std::make_shared<Options>();
  app.add_option("--image", o->image, "Camera image (8-bit)");
  app.add_option("--scan", o->scan, "LiDAR scan in the LiDAR frame (.bin KITTI, .pcd, .ply)");
  app.add_option("--calib", o->calib, "Calibration: calib.yaml, KITTI calib.txt, OpenCalib *-intrinsic.json or folder")
      ->required();
  app.add_option("--kitti-camera", o->kitti_camera, "KITTI camera index (P0..P3)")->check(CLI::Range(0, 3));
  app.add_option("--perturb", o->perturb,
                 "\"dx dy dz droll dpitch dyaw\" (m, deg, camera frame): treat --calib as ground truth and "
                 "start from it perturbed");
  app.add_option("--seed", o->seed, "Random direction for --perturb (keeps its translation length and rotation angle)");
  app.add_option("--method", o->method, "Score: nmi, edge or combined")
      ->check(CLI::IsMember({"nmi", "edge", "combined"}));
  app.add_option("--max-evaluations", o->max_evaluations, "Score evaluations per stage")->check(CLI::PositiveNumber);
  app.add_option("--max-points", o->max_points, "Use at most this many scan points (0 = all)");
  app.add_option("--scale", o->scale, "Image scale for scoring, (0, 1]")->check(CLI::Range(0.01, 1.0));
  app.add_option("--blur", o->blur, "Gaussian blur of the grey image, pixels");
  app.add_option("--coarse-scale", o->coarse_scale, "Scale of the coarse stage (0 = none)")->check(CLI::Range(0.0, 0.99));
  app.add_flag("--rotation-only", o->rotation_only, "Refine the rotation only");
  app.add_option("--out", o->out, "Write the refined (or converted) calibration here");
  app.add_option("--out-format", o->out_format, "yaml, kitti or opencalib (default: by --out's extension)");
  app.add_option("--json", o->json, "Write a JSON report");
  app.add_flag("--quiet", o->quiet, "No progress line");
  return [o]() { return Run(*o); };
});

}  // namespace
}  // namespace camloc::cli
