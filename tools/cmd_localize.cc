// `camloc-cli localize`: localize every frame of a sequence in a map.
//
//   camloc-cli localize --data SEQDIR [--map MAP.pcd] [--model MODEL]
//       --method enforcenet|poseregression|nmi|manhattan --init gt-noise|previous|file:EST.tum
//       [--trans-noise 0.5 --rot-noise 5] [--seed S] --out est.tum [--trace trace.json]
//       [--threads N] [--frames A:B] [--refine-model MODEL2 [--refine-iterations N]]
//
// --refine-model may be repeated (a cascade: each stage from the one before's estimate);
// --refine-iterations then takes one value for all of them or one per stage. --manhattan
// adds a last stage that turns the estimate to the image's lines along the world's axes
// (core/localize/manhattan.h); --method manhattan runs that stage alone from --init;
// --manhattan-early runs it also between the first stage and the refine stages.
// --translation-model adds, after everything, a translation-only iteration of a network
// trained on guesses with little rotation error (what the Manhattan stage leaves).
// --forward-model adds, after the translation stages, an iteration of a network of which
// only the forward (camera z) part of the predicted translation is applied.
// --nmi-polish then adds NMI in a small region, the Manhattan stage again and the last
// translation stage again.
//
// SEQDIR holds images/ (read in name order), calib.yaml and, when there is ground truth,
// poses.tum (world_from_camera, one line per image). The map defaults to SEQDIR/../map.pcd
// (the data set layout). Beside --out (STEM.tum) it writes:
//   STEM.init.txt      the initial poses (TUM), so that a gt-noise run can be repeated
//   STEM.values.txt    "stamp value" per frame (the value head, or the NMI score)
//   STEM.iter<n>.tum   the estimates after iteration n (learned methods)
//   STEM.errors.csv    per-frame errors against poses.tum (when it exists)
//   STEM.spread.txt    "stamp metres" per frame with --starts N: how far the other starts'
//                      ends lie from the estimate (median)
// --threads N localizes N frames at once, each on one thread (--parallel frames, the
// default), so the results do not depend on N; --parallel within (and --init previous,
// whose frames depend on each other) runs one frame at a time on N threads.
// Ctrl-C stops after the frames under way and writes what is done (exit code 130).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/base/parallel.h"
#include "core/base/progress.h"
#include "core/base/timer.h"
#include "core/eval/frame_errors.h"
#include "core/eval/statistics.h"
#include "core/geometry/perturb.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/localize/bundled_chain.h"
#include "core/localize/sequence.h"
#include "core/localize/trace_io.h"
#include "tools/command.h"
#include "tools/localize_chain.h"

namespace camloc::cli {
namespace {

namespace fs = std::filesystem;

CancelFlag g_cancel;
void OnLocalizeSigint(int) { g_cancel.Cancel(); }

Result<std::pair<int, int>> ParseFrames(const std::string& text, int n) {
  if (text.empty()) return std::make_pair(0, n);
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    return Result<std::pair<int, int>>::Error("--frames: expected A:B (frames A to B-1; either may be left out), got '" + text + "'");
  auto num = [&](const std::string& s, int fallback, int* v) {
    if (s.empty()) {
      *v = fallback;
      return true;
    }
    char* end = nullptr;
    const long x = std::strtol(s.c_str(), &end, 10);
    if (*end != '\0' || x < 0) return false;
    *v = static_cast<int>(std::min<long>(x, n));
    return true;
  };
  int a = 0, b = n;
  if (!num(text.substr(0, colon), 0, &a) || !num(text.substr(colon + 1), n, &b))
    return Result<std::pair<int, int>>::Error("--frames: A and B must be non-negative integers, got '" + text + "'");
  if (a >= b) return Result<std::pair<int, int>>::Error("--frames " + text + ": selects no frame of the " + std::to_string(n));
  return std::make_pair(a, b);
}

std::vector<std::string> ListImages(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string StemOf(const std::string& out) {
  const fs::path p(out);
  if (p.extension() == ".tum" || p.extension() == ".txt") return (p.parent_path() / p.stem()).string();
  return out;
}

Status WriteText(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::Error("cannot open '" + tmp + "' for writing");
    f << text;
    f.flush();
    if (!f) return Status::Error("cannot write '" + tmp + "'");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::Error("cannot rename '" + tmp + "' to '" + path + "': " + ec.message());
  return Status::Ok();
}

std::string Num(double v, int precision = 6) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

int Run(const LocalizeArgs& a) {
  const Timer wall;
  // The sequence.
  if (!fs::is_directory(a.data)) return Fail("--data " + a.data + ": not a directory");
  const std::string images_dir = (fs::path(a.data) / "images").string();
  const std::vector<std::string> images = ListImages(images_dir);
  if (images.empty()) return Fail(images_dir + ": no images (.png, .jpg, .bmp, .tif)");
  auto calib = io::ReadCalibration((fs::path(a.data) / "calib.yaml").string());
  if (!calib.ok()) return Fail(calib.message());
  const int n = static_cast<int>(images.size());
  std::optional<Trajectory> gt;
  const std::string gt_path = (fs::path(a.data) / "poses.tum").string();
  if (fs::exists(gt_path)) {
    auto t = io::ReadTrajectory(gt_path, io::TrajectoryFormat::kTum);
    if (!t.ok()) return Fail(t.message());
    if (static_cast<int>(t->size()) != n)
      return Fail(gt_path + ": " + std::to_string(t->size()) + " poses, but " + images_dir + " holds " +
                  std::to_string(n) + " images; expected one pose per image");
    gt = std::move(*t);
  }
  auto range = ParseFrames(a.frames, n);
  if (!range.ok()) return Fail(range.message());
  const auto [first, last] = *range;
  auto stamp_of = [&](int i) { return gt ? gt->stamps[i] : static_cast<double>(i); };

  // Initial poses.
  std::optional<Trajectory> init_file;
  const bool previous = a.init == "previous";
  if (a.init.rfind("file:", 0) == 0) {
    auto t = io::ReadTrajectory(a.init.substr(5));
    if (!t.ok()) return Fail(t.message());
    init_file = std::move(*t);
  } else if (a.init != "gt-noise" && !previous) {
    return Fail("--init: expected gt-noise, previous or file:EST.tum, got '" + a.init + "'");
  }
  if (!init_file && !gt)
    return Fail("--init " + a.init + " needs ground truth (" + gt_path + " is missing); use --init file:EST.tum");
  if (!(a.trans_noise_m >= 0) || !(a.rot_noise_deg >= 0) || !std::isfinite(a.trans_noise_m) || !std::isfinite(a.rot_noise_deg))
    return Fail("--trans-noise and --rot-noise must be finite and >= 0");
  const PerturbationRange noise = PerturbationRange::Symmetric(a.trans_noise_m, a.rot_noise_deg);
  // Several frames at once, each on one thread (results independent of the thread count),
  // or one frame at a time on all of them.
  if (a.parallel != "auto" && a.parallel != "frames" && a.parallel != "within")
    return Fail("--parallel: expected auto, frames or within, got '" + a.parallel + "'");
  if (a.parallel == "frames" && previous)
    return Fail("--parallel frames: with --init previous each frame starts from the one before's estimate, so "
                "frames run one at a time; use --parallel within (or leave --parallel out)");
  const int threads = a.threads > 0 ? a.threads : HardwareThreads();
  const bool frame_parallel = a.parallel != "within" && !previous;
  const int frame_threads = frame_parallel ? 1 : a.threads;  // threads within a frame (0 = all)
  auto initial_of = [&](int i) -> Result<Pose> {
    if (init_file) {
      if (init_file->has_stamps && gt) {
        auto p = init_file->At(stamp_of(i));
        if (!p.ok()) return Result<Pose>::Error(a.init.substr(5) + ": no pose for frame " + std::to_string(i) + ": " + p.message());
        return *p;
      }
      if (i >= static_cast<int>(init_file->size()))
        return Result<Pose>::Error(a.init.substr(5) + ": " + std::to_string(init_file->size()) + " poses, none for frame " + std::to_string(i));
      return init_file->poses[i];
    }
    // Seeded per frame, so a sub-range draws the same perturbations as the whole run.
    return localize::GroundTruthNoiseGuess(gt->poses[i], a.seed, i, noise);
  };

  // Output folders exist before any work is done.
  for (const std::string& path : {a.out, a.trace}) {
    if (path.empty()) continue;
    const fs::path dir = fs::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty()) fs::create_directories(dir, ec);
    if (ec) return Fail("cannot create the folder of " + path + ": " + ec.message());
  }

  // The map and the localizer.
  const std::string map_path = a.map.empty() ? (fs::path(a.data).parent_path() / "map.pcd").string() : a.map;
  if (a.map.empty() && !fs::exists(map_path))
    return Fail("no --map given and " + map_path + " (the data set's map) does not exist");
  auto cloud = io::ReadPointCloud(map_path);
  if (!cloud.ok()) return Fail(cloud.message());
  if (cloud->empty()) return Fail(map_path + ": the map holds no points");
  // Kept until the stages are built (the Manhattan stage reads its axes off it); the
  // renderer keeps its own index.
  auto map_cloud = std::make_shared<const PointCloud>(std::move(*cloud));
  auto renderer = std::make_shared<const render::DepthRenderer>(map_cloud);
  if (!renderer->index_status().ok()) return Fail(map_path + ": " + renderer->index_status().message());

  auto built = BuildLocalizer(a, renderer, *map_cloud, map_path, frame_parallel, frame_threads);
  map_cloud.reset();
  if (!built.ok()) return Fail(built.message());
  const std::shared_ptr<const localize::Localizer> localizer = std::move(built).value();
  const bool learned = a.method == "enforcenet" || a.method == "poseregression";

  // The frames.
  g_cancel.Reset();
  auto old_int = std::signal(SIGINT, OnLocalizeSigint);
  auto old_term = std::signal(SIGTERM, OnLocalizeSigint);
  ConsoleProgress progress(&g_cancel, 0.5, !a.quiet);
  localize::SequenceOptions so;
  so.workers = frame_parallel ? threads : 1;
  so.from_previous = previous;
  so.label = "localize " + a.method;
  so.frame_name = [&images](int i) { return images[i]; };
  const auto load = [&](int i) -> Result<localize::Frame> {
    auto image = io::ReadColorImage(images[i]);
    if (!image.ok()) return image.status();
    return localize::Frame{std::move(*image), calib->camera, i, stamp_of(i)};
  };
  localize::SequenceRun run = localize::LocalizeSequence(*localizer, first, last, load, initial_of, so, &progress);
  progress.Finish();
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  const std::vector<localize::FrameTrace>& done = run.done;
  const std::vector<Pose>& initials = run.initials;
  const std::string& failure = run.failure;

  // Outputs: whatever is done, even after a failure or Ctrl-C.
  const std::string stem = StemOf(a.out);
  Trajectory est, init;
  est.has_stamps = init.has_stamps = true;
  size_t max_iter = 0;
  for (size_t k = 0; k < done.size(); ++k) {
    est.Add(done[k].stamp_s, done[k].result.world_from_camera);
    init.Add(done[k].stamp_s, initials[k]);
    max_iter = std::max(max_iter, done[k].result.iterations.size());
  }
  std::vector<std::string> written;
  auto write = [&](const std::string& path, const Status& st) {
    if (!st.ok()) {
      std::fprintf(stderr, "error: %s\n", st.message().c_str());
      return false;
    }
    written.push_back(path);
    return true;
  };
  bool ok = write(a.out, io::WriteTrajectory(a.out, est, io::TrajectoryFormat::kTum));
  ok &= write(stem + ".init.txt", io::WriteTrajectory(stem + ".init.txt", init, io::TrajectoryFormat::kTum));
  std::ostringstream values;
  values << "# stamp value ("
         << (learned ? "value head V, higher is better"
                     : a.method == "nmi" ? "NMI, higher is better" : "none: the Manhattan stage has no value")
         << ")\n";
  for (const auto& f : done) values << Num(f.stamp_s, 17) << " " << Num(f.result.value) << "\n";
  ok &= write(stem + ".values.txt", WriteText(stem + ".values.txt", values.str()));
  if (a.starts > 1) {
    std::ostringstream spread;
    spread << "# stamp start_spread_m (median distance of the other " << a.starts - 1
           << " starts' ends from the estimate; larger: the starts agree less)\n";
    for (const auto& f : done) spread << Num(f.stamp_s, 17) << " " << Num(f.result.start_spread_m) << "\n";
    ok &= write(stem + ".spread.txt", WriteText(stem + ".spread.txt", spread.str()));
  }
  if (learned) {
    for (size_t it = 0; it < max_iter; ++it) {
      Trajectory t;
      for (const auto& f : done) {
        const auto& its = f.result.iterations;
        t.Add(f.stamp_s, its.empty() ? f.result.initial : its[std::min(it, its.size() - 1)].pose_after);
      }
      const std::string p = stem + ".iter" + std::to_string(it + 1) + ".tum";
      ok &= write(p, io::WriteTrajectory(p, t, io::TrajectoryFormat::kTum));
    }
  }
  // NMI traces hold hundreds of simplex updates a frame: their vertices are left out.
  if (!a.trace.empty()) ok &= write(a.trace, localize::WriteTraceJson(a.trace, done, /*with_candidates=*/learned));

  std::vector<PoseError> errors;
  if (gt) {
    std::vector<Pose> e, g, i0;
    for (size_t k = 0; k < done.size(); ++k) {
      e.push_back(done[k].result.world_from_camera);
      g.push_back(gt->poses[done[k].frame]);
      i0.push_back(initials[k]);
    }
    errors = eval::ComputeFrameErrors(e, g);
    const auto init_errors = eval::ComputeFrameErrors(i0, g);
    std::ostringstream csv;
    csv << "frame,stamp,E_trans_m,E_rot_deg,E_x_m,E_y_m,E_z_m,E_roll_deg,E_pitch_deg,E_yaw_deg,value,"
           "init_E_trans_m,init_E_rot_deg,iterations,evaluations,stop_reason,time_ms,agreeing_starts,start_spread_m\n";
    for (size_t k = 0; k < done.size(); ++k) {
      const PoseError& x = errors[k];
      const auto& r = done[k].result;
      csv << done[k].frame << "," << Num(done[k].stamp_s, 17) << "," << Num(x.trans_m) << "," << Num(x.rot_deg()) << ","
          << Num(x.trans_xyz.x()) << "," << Num(x.trans_xyz.y()) << "," << Num(x.trans_xyz.z()) << ","
          << Num(RadToDeg(x.rpy_rad.x())) << "," << Num(RadToDeg(x.rpy_rad.y())) << "," << Num(RadToDeg(x.rpy_rad.z()))
          << "," << Num(r.value) << "," << Num(init_errors[k].trans_m) << "," << Num(init_errors[k].rot_deg()) << ","
          << r.iterations.size() << "," << r.evaluations << "," << localize::ToString(r.stop_reason) << ","
          << Num(r.total_ms) << "," << r.agreeing_starts << "," << Num(r.start_spread_m) << "\n";
    }
    ok &= write(stem + ".errors.csv", WriteText(stem + ".errors.csv", csv.str()));
  }

  // Summary.
  std::vector<double> ms;
  for (const auto& f : done) ms.push_back(f.result.total_ms);
  std::printf("localized %zu of %d frames with %s in %.1f s", done.size(), last - first, localizer->name().c_str(),
              wall.Seconds());
  if (!ms.empty()) std::printf(" (median %.1f ms a frame)", eval::Median(ms));
  std::printf("\n");
  if (!errors.empty()) {
    const auto s = eval::SummarizeFrameErrors(errors);
    std::printf("E_trans median %.3f m, mean %.3f m, p95 %.3f m; E_rot median %.2f deg, mean %.2f deg, p95 %.2f deg\n",
                s.trans_m.median, s.trans_m.mean, s.trans_m.p95, s.rot_deg.median, s.rot_deg.mean, s.rot_deg.p95);
  }
  for (const auto& p : written) std::printf("wrote %s\n", p.c_str());
  if (!failure.empty()) return Fail(failure);
  if (!ok) return kExitFailure;
  if (progress.Cancelled()) {
    std::fprintf(stderr, "interrupted: %zu frames written\n", done.size());
    return kExitInterrupted;
  }
  return kExitOk;
}

CommandRegistrar registrar("localize", 40, [](CLI::App& app) {
  app.description(
      "Localize every frame of a sequence in a LiDAR map: the learned localizer (EnforceNet, "
      "PoseRegression) or the NMI baseline. Writes the estimates (TUM) and, beside them, "
      "STEM.init.txt, STEM.values.txt, STEM.iter<n>.tum and STEM.errors.csv (with ground truth).");
  auto a = std::make_shared<LocalizeArgs>();
  app.add_option("--data", a->data, "Sequence folder: images/, calib.yaml, poses.tum (ground truth, optional)")->required();
  app.add_option("--map", a->map, "Map point cloud (.pcd, .ply, .bin), world frame; default SEQDIR/../map.pcd");
  app.add_option("--model", a->model, "Model file (learned methods)");
  std::string chains;
  for (const std::string& n : localize::BundledChainNames())
    chains += (chains.empty() ? "" : "; ") + n + ": " + localize::BundledChainNamed(n)->description;
  app.add_option("--chain", a->chain,
                 "A bundled chain in place of --model, --refine-model, --manhattan, --translation-model and "
                 "--forward-model (the README's measured set-ups; models from the resource folder): " + chains)
      ->check(CLI::IsMember(localize::BundledChainNames()));
  app.add_option("--method", a->method, "enforcenet, poseregression, nmi or manhattan (rotation alone, from --init)")->capture_default_str();
  app.add_option("--init", a->init,
                 "Initial poses: gt-noise (ground truth perturbed, seeded), previous (the previous "
                 "frame's estimate; the first frame from gt-noise) or file:EST.tum")
      ->capture_default_str();
  app.add_option("--trans-noise", a->trans_noise_m, "gt-noise: +- metres per axis")->capture_default_str();
  app.add_option("--rot-noise", a->rot_noise_deg, "gt-noise: +- degrees per angle")->capture_default_str();
  app.add_option("--seed", a->seed, "Seed of the gt-noise perturbations and of the candidates")->capture_default_str();
  app.add_option("--out", a->out, "Estimated trajectory (TUM)")->required();
  app.add_option("--trace", a->trace, "Per-iteration trace of every frame (JSON)");
  app.add_option("--threads", a->threads, "Threads for rendering and the network (0 = all)")->capture_default_str();
  app.add_option("--parallel", a->parallel,
                 "frames: as many frames at once as --threads, each on one thread (the results do not depend on "
                 "the thread count); within: one frame at a time on all the threads (results move with the "
                 "thread count); auto: frames, unless --init previous (whose frames depend on each other)")
      ->capture_default_str();
  app.add_option("--frames", a->frames, "Frames A:B (A to B-1; either may be left out)");
  app.add_option("--candidates", a->candidates, "Learned: poses scored per iteration (default 4)");
  app.add_option("--spread-trans", a->spread_trans_m, "Learned: candidate spread in the first iteration, +- m per axis (default 0.25)");
  app.add_option("--spread-rot", a->spread_rot_deg, "Learned: candidate spread, +- deg per angle (default 2.5)");
  app.add_option("--fusion", a->fusion,
                 "Learned: best (the highest-valued candidate's correction; default), mean (the mean of "
                 "all candidates' corrected poses) or weighted (weighted by the values)");
  app.add_option("--iterations", a->iterations, "Learned: max iterations (default 3); nmi: coarse-to-fine levels (default 3)");
  app.add_option("--nmi-channel", a->nmi_channel, "nmi: auto, intensity, depth-edges or both")->capture_default_str();
  app.add_option("--nmi-steps", a->nmi_steps,
                 "nmi and --nmi-polish: the first level's simplex steps T,R, metres and degrees (default 0.4,4; "
                 "--nmi-polish 0.05,0.5; each later level 0.4 of the one before)");
  app.add_option("--nmi-max-offset", a->nmi_max_offset,
                 "nmi and --nmi-polish: poses farther than T m or R deg from the guess are not searched (default "
                 "1.5,15; --nmi-polish 0.3,2; 0 = unbounded)");
  app.add_flag("--nmi-polish", a->nmi_polish,
               "After the translation stages: NMI over the six degrees of freedom in a small region (--nmi-steps, "
               "--nmi-max-offset, --nmi-levels), then the Manhattan stage again (with --manhattan) and the last "
               "--translation-model again (docs/accuracy.md: \"Polishing with mutual information\")");
  app.add_option("--nmi-levels", a->nmi_levels, "--nmi-polish: coarse-to-fine levels (default 2)");
  app.add_option("--refine-model", a->refine_models,
                 "Learned: a second model run from the first one's estimate (e.g. one trained on small "
                 "rotation errors, --range 0.5,1), as plain regression unless --refine-candidates > 1; "
                 "repeat it for more stages, each from the estimate of the one before")
      ->take_all()
      ->expected(1);
  auto* refine_iterations = app.add_option("--refine-iterations", a->refine_iterations,
                 "Iterations of each --refine-model stage: one value for all, or one per stage (default 2)")
      ->take_all()
      ->expected(1);
  app.add_option("--refine-candidates", a->refine_candidates,
                 "Candidates per iteration of each --refine-model stage: one value for all, or one per "
                 "stage (default 1: plain regression)")
      ->take_all()
      ->expected(1);
  app.add_option("--refine-fusion", a->refine_fusion,
                 "How a --refine-model stage with several candidates combines them: best, mean or weighted "
                 "(default: as --fusion)");
  app.add_option("--refine-spread-trans", a->refine_spread_trans_m,
                 "Candidate spread of the --refine-model stages, +- m per axis (default: as --spread-trans)");
  app.add_option("--refine-spread-rot", a->refine_spread_rot_deg,
                 "Candidate spread of the --refine-model stages, +- deg per angle (default: as --spread-rot)");
  app.add_flag("--refine-translation-only", a->refine_translation_only,
               "The --refine-model stage corrects translation only and keeps the rotation");
  app.add_flag("--translation-only", a->translation_only,
               "Learned: apply only the translation of the predicted corrections (not of the refine stages)");
  app.add_flag("--manhattan", a->manhattan,
               "After the other stages, turn the estimate to the orientations of the image's edges along the "
               "world's three axes (rotation only; no map, no learning)");
  app.add_flag("--manhattan-early", a->manhattan_early,
               "With --manhattan and --refine-model: the Manhattan stage also runs right after the first stage, "
               "so the refine stages start from its rotation");
  app.add_option("--manhattan-yaw", a->manhattan_yaw,
                 "Manhattan stage: the map's horizontal axes are x and y turned by this angle about z, degrees, "
                 "or auto: found from the map's walls (camloc-cli info MAP shows them)")
      ->capture_default_str();
  app.add_option("--manhattan-sigma", a->manhattan_sigma_deg,
                 "Angular tolerance of each coarse-to-fine level, degrees (default 4 2 0.5; 2 0.5 with a limit of 1.5)");
  app.add_option("--manhattan-max-correction", a->manhattan_max_correction_deg,
                 "Largest turn searched, degrees (default 6; 1.5: the narrow search alone, the default before)");
  app.add_option("--manhattan-narrow-correction", a->manhattan_narrow_correction_deg,
                 "With a larger --manhattan-max-correction, a second search within this turn runs beside it and "
                 "each level keeps the end that scores higher (degrees, 0 = none; default 1.5)");
  app.add_option("--manhattan-wide-turn-penalty", a->manhattan_wide_turn_penalty,
                 "With both searches, an end turned beyond the narrow limit must score higher by this fraction "
                 "per degree beyond it (default 0.02)");
  app.add_option("--manhattan-width", a->manhattan_width,
                 "Width at which line segments are found, pixels (0 = the image's own; default 0)");
  app.add_option("--manhattan-min-length", a->manhattan_min_length_px,
                 "Shortest line segment used, pixels (default 15)");
  app.add_option("--manhattan-length-exponent", a->manhattan_length_exponent,
                 "A segment weighs its length to this power in the score (default 1.5)");
  app.add_option("--manhattan-segment-tolerance", a->manhattan_segment_tolerance_px,
                 "A segment's direction is trusted to within this many pixels over its length: its tolerance "
                 "is sqrt(sigma^2 + (PX / length)^2), so short segments pull less (0: sigma for all; default 0.5)");
  app.add_option("--manhattan-lsd-scale", a->manhattan_lsd_scales,
                 "Scales at which LSD finds the segments at the image's own size, each in (0, 1]; the segments "
                 "of all of them count (its Gaussian smoothing grows as the scale falls; default 0.5 0.6)");
  app.add_option("--manhattan-refine-sigma", a->manhattan_refine_sigma_px,
                 "Refit each segment's line to the image's edge at sub-pixel precision, the image smoothed by a "
                 "Gaussian of this sigma, pixels (0: LSD's lines as they are; default 0.7)");
  app.add_option("--translation-model", a->translation_models,
                 "A last stage (after --manhattan): one plain-regression iteration of this model whose "
                 "translation alone is applied; repeatable");
  app.add_option("--forward-model", a->forward_models,
                 "After the --translation-model stages: one plain-regression iteration of this model whose "
                 "forward (camera z) translation alone is applied, the sideways and vertical parts dropped; "
                 "repeatable (docs/accuracy.md: \"A 640x480 forward stage\")");
  app.add_flag("--forward-vertical", a->forward_vertical,
               "The --forward-model stages apply the vertical (camera y) part of the translation too, only the "
               "sideways part dropped");
  app.add_option("--translation-mirror", a->translation_mirror,
                 "The --translation-model and --forward-model stages average its prediction over the image and its mirror image "
                 "(core/localize/pose_predictor.h): on (default) or off")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--translation-shift", a->translation_shift_px,
                 "The --translation-model and --forward-model stages also average over the inputs moved by this "
                 "many pixels of the network's input (--translation-shift-pattern; 0: none)");
  app.add_option("--translation-shift-pattern", a->translation_shift_pattern,
                 "--translation-shift's moves: h (left and right) or hv (also up and down; default)")
      ->check(CLI::IsMember({"h", "hv"}));
  app.add_option("--starts", a->starts,
                 "Run the whole localizer from N starts, the guess and N-1 around it, and keep the end most of "
                 "them agree on (errors.csv: agreeing_starts, start_spread_m)")->capture_default_str();
  auto* start_spread = app.add_option("--start-spread", a->start_spread,
                                      "--starts: +-T m per axis, +-R deg per angle around the guess")
                           ->capture_default_str();
  auto* start_radius =
      app.add_option("--start-radius", a->start_radius_m, "--starts: ends closer than this (m) agree")->capture_default_str();
  auto* start_fusion = app.add_option("--start-fusion", a->start_fusion,
                                      "--starts: keep the chosen end, or the mean of the ends that agree with it "
                                      "(within --start-radius; docs/accuracy.md: \"Averaging the starts' ends\")")
                           ->check(CLI::IsMember({"chosen", "mean"}))
                           ->capture_default_str();
  app.add_flag("--quiet", a->quiet, "No progress line");
  return [a, start_spread, start_radius, start_fusion, refine_iterations]() {
    a->start_options_given = start_spread->count() + start_radius->count() + start_fusion->count() > 0;
    a->refine_iterations_given = refine_iterations->count() > 0;
    if (const Status st = ApplyBundledChain(a.get()); !st.ok()) return Fail(st.message());
    return Run(*a);
  };
});

}  // namespace
}  // namespace camloc::cli
