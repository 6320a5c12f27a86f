// `camloc-cli eval`: trajectory metrics with evo's definitions, per-frame errors as in the
// paper, and the paper's tables from a results directory.
//
//   camloc-cli eval --gt GT --est EST [--format tum|kitti|euroc|auto]
//                   [--metric ape|rpe|frame] [--align none|se3|sim3|origin]
//                   [--relation trans|rot-deg|rot-rad|rot-part|full|point-distance]
//                   [--delta 1 --delta-unit frames|m] [--t-max-diff 0.01] [--json out.json]
//   camloc-cli eval --dataset ROOT --results DIR [--out DIR/tables]
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "core/eval/frame_errors.h"
#include "core/eval/paper_table.h"
#include "core/eval/results.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "tools/command.h"

namespace camloc::cli {
namespace {

using nlohmann::json;

struct EvalArgs {
  std::string gt, est, format = "auto", gt_times, est_times;
  std::string metric = "ape", align = "none", relation = "trans", delta_unit = "frames";
  double delta = 1.0, t_max_diff = 0.01, t_offset = 0.0, rel_delta_tol = 0.1;
  int n_to_align = -1;
  bool all_pairs = false, pairs_from_reference = false;
  std::string json_path;
  // Tables.
  std::string dataset, results, out, statistic = "mean";
  bool centimetres = false;
  int precision = 3;
  double failure_m = 0.2, value_threshold = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  double spread_threshold_m = 0.1;  // start_agreement.csv: a spread above this flags a frame
  bool value_is_cost = false;
};

// NaN and infinities are not JSON numbers: write null.
json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json StatsJson(const eval::Statistics& s, bool with_p95) {
  json j{{"rmse", Number(s.rmse)}, {"mean", Number(s.mean)}, {"median", Number(s.median)},
         {"std", Number(s.std)},   {"min", Number(s.min)},   {"max", Number(s.max)},
         {"sse", Number(s.sse)}};
  if (with_p95) j["p95"] = Number(s.p95);
  j["count"] = s.count;
  return j;
}

Status WriteJson(const std::string& path, const json& j) {
  std::ofstream out(path);
  if (!out) return Status::Error(path + ": cannot open for writing");
  out << j.dump(2) << "\n";
  if (!out) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Result<Trajectory> Load(const std::string& path, io::TrajectoryFormat format, const std::string& times) {
  return io::ReadTrajectory(path, format, times);
}

void PrintStats(const eval::Statistics& s) {
  // evo's order and names; 9 significant digits so that 6 can be compared safely.
  std::printf("       max  %.9g\n      mean  %.9g\n    median  %.9g\n       min  %.9g\n      rmse  %.9g\n"
              "       sse  %.9g\n       std  %.9g\n",
              s.max, s.mean, s.median, s.min, s.rmse, s.sse, s.std);
}

int RunTrajectoryMetric(const EvalArgs& a) {
  auto format = io::ParseTrajectoryFormat(a.format);
  if (!format.ok()) return Fail(format.message());
  auto gt = Load(a.gt, *format, a.gt_times);
  if (!gt.ok()) return Fail(gt.message());
  auto est = Load(a.est, *format, a.est_times);
  if (!est.ok()) return Fail(est.message());

  eval::MetricOptions o;
  auto alignment = eval::ParseAlignment(a.align);
  if (!alignment.ok()) return Fail(alignment.message());
  auto relation = eval::ParsePoseRelation(a.relation);
  if (!relation.ok()) return Fail(relation.message());
  auto delta_unit = eval::ParseDeltaUnit(a.delta_unit);
  if (!delta_unit.ok()) return Fail(delta_unit.message());
  o.alignment = *alignment;
  o.relation = *relation;
  o.delta_unit = *delta_unit;
  o.delta = a.delta;
  o.t_max_diff_s = a.t_max_diff;
  o.t_offset_s = a.t_offset;
  o.n_to_align = a.n_to_align;
  o.rel_delta_tol = a.rel_delta_tol;
  o.all_pairs = a.all_pairs;
  o.pairs_from_reference = a.pairs_from_reference;
  if (Status s = o.Check(); !s.ok()) return Fail(s.message());

  json j{{"gt", a.gt}, {"est", a.est}, {"metric", a.metric}, {"align", a.align}, {"t_max_diff", a.t_max_diff},
         {"t_offset", a.t_offset}};
  if (a.metric == "frame") {
    // Per-frame errors as in the paper: associated, aligned as asked, in the gt camera frame.
    auto assoc = eval::Associate(*gt, *est, o.t_max_diff_s, o.t_offset_s);
    if (!assoc.ok()) return Fail(assoc.message());
    std::vector<Pose> ref_poses, est_poses;
    for (size_t k = 0; k < assoc->size(); ++k) {
      ref_poses.push_back(gt->poses[assoc->ref_ids[k]]);
      est_poses.push_back(est->poses[assoc->est_ids[k]]);
    }
    auto aligned = eval::AlignPoses(ref_poses, est_poses, o.alignment, o.n_to_align);
    if (!aligned.ok()) return Fail(aligned.message());
    const auto errors = eval::ComputeFrameErrors(*aligned, ref_poses);
    const eval::FrameErrorSummary s = eval::SummarizeFrameErrors(errors);
    std::printf("per-frame errors in the ground-truth camera frame, %zu of %zu possible pairs (%s)\n",
                assoc->size(), assoc->max_pairs, a.align.c_str());
    std::printf("%-14s %12s %12s %12s %12s %12s\n", "", "mean", "median", "rmse", "p95", "max");
    const std::pair<const char*, eval::ErrorColumn> cols[] = {
        {"E_trans (m)", eval::ErrorColumn::kTransM},     {"E_rot (deg)", eval::ErrorColumn::kRotDeg},
        {"E_rot (rad)", eval::ErrorColumn::kRotRad},     {"|E_x| (m)", eval::ErrorColumn::kAbsXM},
        {"|E_y| (m)", eval::ErrorColumn::kAbsYM},        {"|E_z| (m)", eval::ErrorColumn::kAbsZM},
        {"|E_roll| (deg)", eval::ErrorColumn::kAbsRollDeg}, {"|E_pitch| (deg)", eval::ErrorColumn::kAbsPitchDeg},
        {"|E_yaw| (deg)", eval::ErrorColumn::kAbsYawDeg}};
    const char* keys[] = {"trans_m", "rot_deg", "rot_rad", "abs_x_m", "abs_y_m", "abs_z_m",
                          "abs_roll_deg", "abs_pitch_deg", "abs_yaw_deg"};
    json cj;
    for (size_t c = 0; c < 9; ++c) {
      const eval::Statistics& st = eval::SummaryColumn(s, cols[c].second);
      std::printf("%-14s %12.6g %12.6g %12.6g %12.6g %12.6g\n", cols[c].first, st.mean, st.median, st.rmse, st.p95,
                  st.max);
      cj[keys[c]] = StatsJson(st, true);
    }
    j["num_pairs"] = assoc->size();
    j["max_pairs"] = assoc->max_pairs;
    j["columns"] = cj;
  } else if (a.metric == "ape" || a.metric == "rpe") {
    auto r = a.metric == "ape" ? eval::ComputeApe(*gt, *est, o) : eval::ComputeRpe(*gt, *est, o);
    if (!r.ok()) return Fail(r.message());
    std::printf("%s\n", r->title.c_str());
    std::printf("compared %zu %s (%zu of %zu possible pose pairs associated%s)\n", r->errors.size(),
                a.metric == "ape" ? "absolute pose pairs" : "relative pose pairs", r->association.size(),
                r->association.max_pairs, r->association.by_index ? ", by index" : "");
    PrintStats(r->stats);
    j["title"] = r->title;
    j["relation"] = a.relation;
    j["unit"] = eval::UnitOf(o.relation);
    if (a.metric == "rpe") {
      j["delta"] = a.delta;
      j["delta_unit"] = a.delta_unit;
      j["all_pairs"] = a.all_pairs;
    }
    j["num_pairs"] = r->association.size();
    j["max_pairs"] = r->association.max_pairs;
    j["stats"] = StatsJson(r->stats, false);
    json m = json::array();
    const Eigen::Matrix4d T = r->alignment.Matrix();
    for (int i = 0; i < 4; ++i) m.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
    j["alignment_sim3"] = m;
    j["alignment_scale"] = r->alignment.scale;
    json errors = json::array(), stamps = json::array();
    for (double e : r->errors) errors.push_back(Number(e));
    for (double t : r->stamps) stamps.push_back(t);
    j["errors"] = errors;
    j[r->association.by_index ? "indices" : "timestamps"] = stamps;
  } else {
    return Fail("unknown metric '" + a.metric + "' (expected ape, rpe or frame)");
  }
  if (!a.json_path.empty()) {
    if (Status s = WriteJson(a.json_path, j); !s.ok()) return Fail(s.message());
    std::fprintf(stderr, "wrote %s\n", a.json_path.c_str());
  }
  return kExitOk;
}

int RunTables(const EvalArgs& a) {
  eval::TableOptions t;
  if (a.statistic == "mean") t.statistic = eval::TableStatistic::kMean;
  else if (a.statistic == "median") t.statistic = eval::TableStatistic::kMedian;
  else if (a.statistic == "rmse") t.statistic = eval::TableStatistic::kRmse;
  else return Fail("unknown statistic '" + a.statistic + "' (expected mean, median or rmse)");
  t.centimetres = a.centimetres;
  t.precision = a.precision;
  eval::ValueHeadOptions v;
  v.failure_trans_m = a.failure_m;
  v.value_threshold = a.value_threshold;
  v.higher_value_means_worse = a.value_is_cost;
  eval::ResultsOptions r;
  r.t_max_diff_s = a.t_max_diff;
  ConsoleProgress progress;
  auto results = eval::LoadResults(a.dataset, a.results, r, &progress);
  progress.Finish();
  if (!results.ok()) return Fail(results.message());
  const std::string out = a.out.empty() ? a.results + "/tables" : a.out;
  auto written = eval::WriteTables(out, *results, t, v, eval::StartSpreadOptions(a.failure_m, a.spread_threshold_m));
  if (!written.ok()) return Fail(written.message());
  std::printf("%s", eval::FormatMarkdown(eval::BuildPaperTable(eval::ToTableEntries(*results), t), t).c_str());
  for (const auto& p : *written) std::fprintf(stderr, "wrote %s\n", p.c_str());
  return kExitOk;
}

CommandRegistrar registrar("eval", 60, [](CLI::App& app) {
  app.description(
      "Evaluate estimated poses: APE / RPE as evo computes them (--gt, --est), per-frame errors as in "
      "the paper (--metric frame), or the paper's tables from a results directory (--dataset, --results)");
  auto a = std::make_shared<EvalArgs>();
  auto* gt = app.add_option("--gt", a->gt, "ground-truth trajectory (the reference)");
  auto* est = app.add_option("--est", a->est, "estimated trajectory");
  app.add_option("--format", a->format, "file format of both trajectories: tum, kitti, euroc or auto")
      ->capture_default_str();
  app.add_option("--gt-times", a->gt_times, "times file giving KITTI ground-truth poses timestamps");
  app.add_option("--est-times", a->est_times, "times file giving KITTI estimated poses timestamps");
  app.add_option("--metric", a->metric, "ape, rpe or frame (per-frame errors in the camera frame)")
      ->capture_default_str();
  app.add_option("--align", a->align, "none, se3 (Umeyama), sim3 (Umeyama with scale) or origin")
      ->capture_default_str();
  app.add_option("--relation", a->relation, "trans, rot-deg, rot-rad, rot-part, full or point-distance")
      ->capture_default_str();
  app.add_option("--delta", a->delta, "RPE pair spacing")->capture_default_str();
  app.add_option("--delta-unit", a->delta_unit, "RPE delta unit: frames or m")->capture_default_str();
  app.add_flag("--all-pairs", a->all_pairs, "RPE: all pairs instead of consecutive ones");
  app.add_flag("--pairs-from-reference", a->pairs_from_reference, "RPE: choose pairs on the reference");
  app.add_option("--delta-tol", a->rel_delta_tol, "RPE all pairs in metres: relative tolerance")
      ->capture_default_str();
  app.add_option("--n-to-align", a->n_to_align, "poses used for Umeyama, from the start (-1 = all)")
      ->capture_default_str();
  app.add_option("--t-max-diff", a->t_max_diff, "association tolerance in seconds")->capture_default_str();
  app.add_option("--t-offset", a->t_offset, "seconds added to the estimate's timestamps")->capture_default_str();
  app.add_option("--json", a->json_path, "write the result as JSON");
  auto* dataset = app.add_option("--dataset", a->dataset, "dataset root (ROOT/G<i>/<sequence>/poses.tum)");
  auto* results = app.add_option(
      "--results", a->results, "results directory (DIR/<source>/<training>/<method>/G<i>/<sequence>.tum)");
  app.add_option("--out", a->out, "where the tables go (default RESULTS/tables)");
  app.add_option("--statistic", a->statistic, "table cells: mean, median or rmse over frames")
      ->capture_default_str();
  app.add_flag("--cm", a->centimetres, "tables: translations in centimetres");
  app.add_option("--precision", a->precision, "tables: decimals in Markdown")->capture_default_str();
  app.add_option("--failure-m", a->failure_m, "value head: E_trans above which a frame failed (m)")
      ->capture_default_str();
  app.add_option("--value-threshold", a->value_threshold,
                 "value head: flag frames whose value is below this (above it with --value-is-cost); "
                 "default none: only the rank correlation and the ROC area");
  app.add_option("--spread-threshold", a->spread_threshold_m,
                 "start_agreement.csv (runs of camloc-cli localize --starts): flag frames whose start spread "
                 "exceeds this (m)")
      ->capture_default_str();
  app.add_flag("--value-is-cost", a->value_is_cost,
               "value head: larger values mean a worse frame (camloc-cli localize writes scores where "
               "larger is better)");
  gt->needs(est);
  est->needs(gt);
  dataset->needs(results);
  results->needs(dataset);
  gt->excludes(dataset);
  dataset->excludes(gt);
  return [a, gt, dataset]() {
    if (gt->count() > 0) return RunTrajectoryMetric(*a);
    if (dataset->count() > 0) return RunTables(*a);
    std::fprintf(stderr, "error: give --gt and --est, or --dataset and --results (see --help)\n");
    return static_cast<int>(kExitUsage);
  };
});

}  // namespace
}  // namespace camloc::cli
