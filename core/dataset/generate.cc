#include "core/dataset/generate.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/base/timer.h"
#include "core/dataset/layout.h"
#include "core/dataset/splits.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "core/sim/random.h"
#include "core/sim/ray_scene.h"

namespace camloc::dataset {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
constexpr int kImageUnits = 30;  // progress units of one image (a LiDAR scan is one unit)

std::string Hex(uint64_t v) {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
  return b;
}

uint64_t HashString(const std::string& s) {
  uint64_t h = 0x84222325CBF29CE4ull;
  for (unsigned char c : s) h = sim::HashCombine(h, c);
  return h;
}

Status WriteText(const std::string& path, const std::string& text, bool atomic) {
  const std::string target = atomic ? path + ".tmp" + std::to_string(::getpid()) : path;
  {
    std::ofstream f(target, std::ios::binary);
    if (!f) return Status::Error("cannot write " + target);
    f << text;
    f.flush();
    if (!f.good()) return Status::Error("cannot write " + target + " (disk full?)");
  }
  if (atomic) {
    std::error_code ec;
    fs::rename(target, path, ec);
    if (ec) return Status::Error("cannot rename " + target + " to " + path + ": " + ec.message());
  }
  return Status::Ok();
}

json TimeJson(const sim::CollectionTime& t) {
  return {{"index", t.index}, {"lights_off_fraction", t.lights_off_fraction}, {"exposure", t.exposure},
          {"gain", t.gain}, {"color_temperature_k", t.color_temperature_k}, {"ambient", t.ambient},
          {"daylight", t.daylight}, {"noise_sigma", t.noise_sigma}, {"car_change_fraction", t.car_change_fraction}};
}

// Everything that changes the output, so that a rerun can tell its own sequences.
std::string OptionsFingerprint(const GenerateOptions& o) {
  json j = {{"seed", o.seed}, {"frames", o.frames}, {"width", o.width}, {"height", o.height}, {"fx", o.fx},
            {"fy", o.fy},
            {"garage", {o.garage.min_width_m, o.garage.max_width_m, o.garage.min_depth_m, o.garage.max_depth_m,
                        o.garage.min_pillar_spacing_m, o.garage.max_pillar_spacing_m, o.garage.min_height_m,
                        o.garage.max_height_m, o.garage.occupancy}},
            {"survey", {o.survey.lidar.beams, o.survey.lidar.min_elevation_deg, o.survey.lidar.max_elevation_deg,
                        o.survey.lidar.azimuth_step_deg, o.survey.lidar.rate_hz, o.survey.lidar.min_range_m,
                        o.survey.lidar.max_range_m, o.survey.lidar.range_noise_m, o.survey.lidar.dropout,
                        o.survey.lidar.mount_height_m, o.survey.speed_mps, o.survey.scan_spacing_m,
                        o.survey.pose_noise_m, o.survey.pose_noise_deg, o.survey.voxel_m}},
            {"trajectory", {o.trajectory.min_spacing_m, o.trajectory.max_spacing_m, o.trajectory.speed_mps,
                            o.trajectory.lateral_amplitude_m, o.trajectory.time_jitter_m, o.trajectory.corner_radius_m}},
            {"render", {o.render.shadow_lights, o.render.light_range_m, o.render.light_scale, o.render.vignetting,
                        o.render.noise}},
            {"version", 1}};
  return j.dump();
}

bool CompleteWithKey(const fs::path& dir, const std::string& key) {
  std::ifstream f(dir / kMetaFile);
  if (!f) return false;
  try {
    const json j = json::parse(f);
    return j.value("generator_key", "") == key;
  } catch (...) {
    return false;
  }
}
}  // namespace

uint64_t GarageSeed(uint64_t seed, int garage) {
  return sim::HashOf(seed, 0x6A7A6Eull, static_cast<uint64_t>(garage));
}

Pose VehicleFromCamera(int k) {
  Eigen::Matrix3d R;  // columns: camera x, y, z in the vehicle frame
  Eigen::Vector3d t;
  double pitch_down_deg = 0;
  switch (k) {
    case 0: R << 0, 0, 1, -1, 0, 0, 0, -1, 0; t = {1.6, 0.0, 1.35}; pitch_down_deg = 3; break;
    case 1: R << 1, 0, 0, 0, 0, 1, 0, -1, 0; t = {0.8, 0.9, 1.30}; pitch_down_deg = 2; break;
    case 2: R << 0, 0, -1, 1, 0, 0, 0, -1, 0; t = {-0.9, 0.0, 1.30}; pitch_down_deg = 3; break;
    default: R << -1, 0, 0, 0, 0, -1, 0, -1, 0; t = {0.8, -0.9, 1.30}; pitch_down_deg = 2; break;
  }
  // Tilting the optical axis down is a rotation about the camera x axis by -angle.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-DegToRad(pitch_down_deg), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Pose(Eigen::Matrix3d(R * tilt), t);
}

Result<GenerateOptions> GenerateOptions::Preset(const std::string& name) {
  GenerateOptions o;
  if (name == "demo") return o;
  if (name == "paper") {
    o.garages = 2;
    o.times = 3;
    o.trajectories = 3;
    o.mountings = 2;
    o.frames = 60;
    o.garage = sim::GarageOptions();
    o.garage.max_width_m = 90;  // keeps the survey within minutes on two cores
    o.garage.max_depth_m = 60;
    return o;
  }
  if (name == "tiny") {
    o.times = 2;
    o.trajectories = 1;
    o.mountings = 2;
    o.frames = 4;
    o.width = 80;
    o.height = 60;
    o.fx = o.fy = 62.5;
    o.garage = sim::GarageOptions::Tiny();
    o.survey.scan_spacing_m = 4.0;
    return o;
  }
  return Result<GenerateOptions>::Error("unknown preset '" + name + "' (expected demo, paper or tiny)");
}

Status GenerateOptions::Check() const {
  std::ostringstream e;
  if (out_dir.empty()) e << "output folder: expected a path, got nothing";
  else if (garages < 1 || garages > 100) e << "garages: expected 1..100, got " << garages;
  else if (times < 1 || times > 100) e << "collection times: expected 1..100, got " << times;
  else if (trajectories < 1 || trajectories > 100) e << "trajectories: expected 1..100, got " << trajectories;
  else if (mountings < 1 || mountings > 4) e << "mountings: expected 1..4, got " << mountings;
  else if (frames < 1 || frames > 100000) e << "frames: expected 1..100000 per sequence, got " << frames;
  else if (width < 8 || height < 8 || width > 8192 || height > 8192)
    e << "image size: expected 8..8192 pixels a side, got " << width << " x " << height;
  else if (!(fx > 0 && fy > 0)) e << "focal length: expected fx, fy > 0 pixels, got " << fx << ", " << fy;
  if (!e.str().empty()) return Status::Error("generate: " + e.str());
  CAMLOC_RETURN_IF_ERROR(garage.Check());
  CAMLOC_RETURN_IF_ERROR(survey.Check());
  CAMLOC_RETURN_IF_ERROR(trajectory.Check());
  CAMLOC_RETURN_IF_ERROR(render.Check());
  return Status::Ok();
}

Result<GenerateReport> GenerateDataset(const GenerateOptions& o, Progress* progress) {
  CAMLOC_RETURN_IF_ERROR(o.Check());
  NullProgress null_progress;
  Progress* prog = progress ? progress : &null_progress;
  Timer total_timer;
  GenerateReport report;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir))
    return Result<GenerateReport>::Error("generate: cannot create the output folder " + o.out_dir +
                                         (ec ? ": " + ec.message() : ""));
  {  // Fail early when the folder is not writable.
    const std::string probe = o.out_dir + "/.write-test-" + std::to_string(::getpid());
    std::ofstream f(probe);
    if (!f) return Result<GenerateReport>::Error("generate: the output folder " + o.out_dir + " is not writable");
    f.close();
    fs::remove(probe, ec);
  }
  const std::string fingerprint = OptionsFingerprint(o);
  const uint64_t options_hash = HashString(fingerprint);

  // Garages first (cheap): they fix the amount of work for the progress line.
  std::vector<std::shared_ptr<const sim::Garage>> garages;
  int64_t total_units = 0;
  std::vector<int> survey_scans;
  for (int g = 0; g < o.garages; ++g) {
    auto garage = sim::BuildGarage(o.garage, GarageSeed(o.seed, g), g);
    if (!garage.ok()) return Result<GenerateReport>::Error("generate: " + garage.message());
    garages.push_back(*garage);
    const auto path = sim::DensePath::FromWaypoints(sim::SurveyWaypoints(**garage), 3.5);
    survey_scans.push_back(std::max(1, static_cast<int>(path.length() / o.survey.scan_spacing_m)));
    total_units += survey_scans.back();
  }
  total_units += static_cast<int64_t>(o.garages) * o.times * o.trajectories * o.mountings * o.frames * kImageUnits;
  int64_t done_units = 0;
  const PinholeCamera camera(o.fx, o.fy, 0.5 * (o.width - 1), 0.5 * (o.height - 1), o.width, o.height);
  std::map<std::string, int> sequence_frames;
  auto cancelled = [&]() { return Result<GenerateReport>::Error("generate: cancelled"); };

  for (int g = 0; g < o.garages; ++g) {
    const sim::Garage& garage = *garages[g];
    const fs::path gdir = fs::path(o.out_dir) / GarageDirName(g);
    fs::create_directories(gdir, ec);
    if (ec) return Result<GenerateReport>::Error("generate: cannot create " + gdir.string() + ": " + ec.message());
    const std::string garage_key = Hex(sim::HashCombine(options_hash, static_cast<uint64_t>(g)));
    std::vector<sim::CollectionTime> times;
    for (int t = 0; t < o.times; ++t) times.push_back(sim::MakeCollectionTime(garage, t));

    // --- the LiDAR survey at time 0
    if (!(CompleteWithKey(gdir, garage_key) && fs::exists(gdir / kMapFile))) {
      fs::remove(gdir / kMetaFile, ec);
      Timer t;
      const sim::World world = sim::BuildWorld(garages[g], times[0]);
      auto scene = sim::RayScene::Build(world.mesh);
      if (!scene.ok()) return Result<GenerateReport>::Error("generate: " + scene.message());
      struct Offset : Progress {
        Progress* inner; int64_t base, total; std::string what;
        void Report(int64_t d, int64_t, const std::string&) override { inner->Report(base + d, total, what); }
        bool Cancelled() const override { return inner->Cancelled(); }
      } sub;
      sub.inner = prog;
      sub.base = done_units;
      sub.total = total_units;
      sub.what = GarageDirName(g) + " lidar survey";
      sim::SurveyOptions so = o.survey;
      so.threads = o.threads;
      so.seed = sim::HashOf(o.seed, 0x1D4Aull, static_cast<uint64_t>(g));
      auto survey = sim::RunSurvey(world, **scene, so, &sub);
      if (!survey.ok()) {
        if (prog->Cancelled()) return cancelled();
        return Result<GenerateReport>::Error("generate: " + survey.message());
      }
      CAMLOC_RETURN_IF_ERROR(io::WritePcd((gdir / kMapFile).string(), survey->map, io::PcdEncoding::kBinary));
      json times_json = json::array();
      for (const auto& tm : times) times_json.push_back(TimeJson(tm));
      json meta = {
          {"format", "camloc-garage"}, {"version", 1}, {"index", g}, {"seed", garage.seed},
          {"generator_key", garage_key},
          {"frame", "world: origin at a floor corner, x along the width, y along the depth, z up; metres"},
          {"width_m", garage.width_m}, {"depth_m", garage.depth_m}, {"height_m", garage.height_m},
          {"pillar_spacing_m", {garage.spacing_x_m, garage.spacing_y_m}}, {"round_pillars", garage.round_pillars},
          {"cells", {garage.cells_x, garage.cells_y}}, {"bays", garage.bays.size()}, {"lights", garage.lights.size()},
          {"triangles_at_survey", world.mesh.num_triangles()}, {"cars_at_survey", world.cars.size()},
          {"collection_times", times_json},
          {"map", {{"file", kMapFile}, {"points", survey->map.size()}, {"voxel_m", o.survey.voxel_m},
                   {"intensity", "0-255: 255 * reflectivity * cos(incidence angle), averaged per voxel"},
                   {"scans", survey->world_from_lidar.size()}, {"scan_spacing_m", o.survey.scan_spacing_m},
                   {"rays", survey->rays}, {"returns", survey->returns},
                   {"pose_noise_m", o.survey.pose_noise_m}, {"pose_noise_deg", o.survey.pose_noise_deg}}},
          {"lidar", {{"model", "VLP-16-like"}, {"beams", o.survey.lidar.beams},
                     {"elevation_deg", {o.survey.lidar.min_elevation_deg, o.survey.lidar.max_elevation_deg}},
                     {"azimuth_step_deg", o.survey.lidar.azimuth_step_deg}, {"rate_hz", o.survey.lidar.rate_hz},
                     {"max_range_m", o.survey.lidar.max_range_m}, {"range_noise_m", o.survey.lidar.range_noise_m},
                     {"dropout", o.survey.lidar.dropout}, {"mount_height_m", o.survey.lidar.mount_height_m}}}};
      CAMLOC_RETURN_IF_ERROR(WriteText((gdir / kMetaFile).string(), meta.dump(2) + "\n", true));
      report.survey_seconds += t.Seconds();
      report.lidar_rays += survey->rays;
      ++report.garages_surveyed;
    }
    done_units += survey_scans[g];
    prog->Report(done_units, total_units, GarageDirName(g) + " lidar survey");

    // --- camera sequences
    for (int t = 0; t < o.times; ++t) {
      std::unique_ptr<sim::World> world;
      std::shared_ptr<sim::RayScene> scene;
      std::unique_ptr<sim::CameraRenderer> renderer;
      for (int j = 0; j < o.trajectories; ++j) {
        std::unique_ptr<Trajectory> vehicle;
        for (int k = 0; k < o.mountings; ++k) {
          const SequenceId id{g, t, j, k};
          const std::string name = SequenceName(id);
          const std::string key = Hex(sim::HashCombine(options_hash, HashString(name)));
          const fs::path final_dir = gdir / SequenceDirName(id);
          sequence_frames[name] = o.frames;
          if (CompleteWithKey(final_dir, key)) {
            ++report.sequences_skipped;
            done_units += static_cast<int64_t>(o.frames) * kImageUnits;
            prog->Report(done_units, total_units, name + " (already complete)");
            continue;
          }
          if (fs::exists(final_dir) && !o.overwrite) {
            if (fs::exists(final_dir / kMetaFile))
              return Result<GenerateReport>::Error("generate: " + final_dir.string() +
                                                   " holds a sequence made with other options; pass overwrite to replace it");
          }
          if (!world) {
            world = std::make_unique<sim::World>(sim::BuildWorld(garages[g], times[t]));
            auto s = sim::RayScene::Build(world->mesh);
            if (!s.ok()) return Result<GenerateReport>::Error("generate: " + s.message());
            scene = *s;
            sim::CameraRenderOptions ro = o.render;
            ro.threads = o.threads;
            renderer = std::make_unique<sim::CameraRenderer>(*world, scene, ro);
          }
          if (!vehicle) {
            auto v = sim::MakeVehicleTrajectory(garage, j, t, o.frames, o.trajectory);
            if (!v.ok()) return Result<GenerateReport>::Error("generate: " + name + ": " + v.message());
            vehicle = std::make_unique<Trajectory>(std::move(*v));
          }
          const fs::path tmp = gdir / (".tmp-" + SequenceDirName(id));
          fs::remove_all(tmp, ec);
          fs::create_directories(tmp / kImagesDir, ec);
          if (ec) return Result<GenerateReport>::Error("generate: cannot create " + tmp.string() + ": " + ec.message());
          auto fail = [&](const std::string& msg) {
            std::error_code e2;
            fs::remove_all(tmp, e2);
            return Result<GenerateReport>::Error(msg);
          };
          const Pose vehicle_from_camera = VehicleFromCamera(k);
          Trajectory poses;
          Timer rt;
          for (int f = 0; f < o.frames; ++f) {
            if (prog->Cancelled()) {
              fail("");
              return cancelled();
            }
            const Pose world_from_camera = vehicle->poses[f] * vehicle_from_camera;
            sim::RenderStats stats;
            const cv::Mat image = renderer->Render(camera, world_from_camera,
                                                   sim::HashOf(o.seed, HashString(name), static_cast<uint64_t>(f)),
                                                   nullptr, &stats);
            report.camera_rays += stats.primary_rays + stats.shadow_rays;
            const Status ws = io::WriteImage((tmp / kImagesDir / ImageFileName(f)).string(), image);
            if (!ws.ok()) return fail("generate: " + ws.message());
            poses.Add(vehicle->stamps[f], world_from_camera);
            ++report.images;
            done_units += kImageUnits;
            prog->Report(done_units, total_units, name);
          }
          report.render_seconds += rt.Seconds();
          Status s = io::WriteTrajectory((tmp / kPosesFile).string(), poses, io::TrajectoryFormat::kTum);
          if (!s.ok()) return fail("generate: " + s.message());
          io::Calibration calib;
          calib.camera = camera;
          calib.camera_from_vehicle = vehicle_from_camera.Inverse();
          calib.camera_from_lidar = vehicle_from_camera.Inverse() * sim::VehicleFromLidar(o.survey.lidar);
          calib.format = "camloc-yaml";
          s = io::WriteCalibrationYaml((tmp / kCalibFile).string(), calib);
          if (!s.ok()) return fail("generate: " + s.message());
          json meta = {{"format", "camloc-sequence"}, {"version", 1}, {"name", name}, {"garage", g}, {"time", t},
                       {"trajectory", j}, {"mounting", k}, {"mounting_name", MountingName(k)},
                       {"frames", o.frames}, {"image_width", o.width}, {"image_height", o.height},
                       {"images", std::string(kImagesDir) + "/%06d.png"},
                       {"poses", {{"file", kPosesFile}, {"format", "tum"}, {"frame", "world_from_camera (OpenCV camera: x right, y down, z forward)"}}},
                       {"calibration", kCalibFile}, {"collection_time", TimeJson(times[t])},
                       {"parked_cars", world->cars.size()}, {"lights_on", std::count(world->light_on.begin(), world->light_on.end(), 1)},
                       {"path_length_m", poses.PathLength()}, {"seed", o.seed}, {"generator_key", key}};
          s = WriteText((tmp / kMetaFile).string(), meta.dump(2) + "\n", false);
          if (!s.ok()) return fail("generate: " + s.message());
          if (fs::exists(final_dir)) fs::remove_all(final_dir, ec);
          fs::rename(tmp, final_dir, ec);
          if (ec) return fail("generate: cannot rename " + tmp.string() + " to " + final_dir.string() + ": " + ec.message());
          ++report.sequences_written;
        }
      }
    }
  }
  CAMLOC_RETURN_IF_ERROR(WriteSplitsJson(o.out_dir + "/" + kSplitsFile, MakeSplits(sequence_frames)));
  report.total_seconds = total_timer.Seconds();
  return report;
}

}  // namespace camloc::dataset
