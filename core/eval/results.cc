#include "core/eval/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <tuple>

#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"

namespace camloc::eval {
namespace {

namespace fs = std::filesystem;

struct Found {
  std::string source, training, method, sequence;
  fs::path estimate;
  std::vector<fs::path> iterations;  // index n-1 holds .iter<n>.tum
  fs::path values;                   // empty when absent
  fs::path spread;                   // empty when absent
};

// Reads "t value" lines; '#' starts a comment.
Result<std::vector<std::pair<double, double>>> ReadValues(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Result<std::vector<std::pair<double, double>>>::Error(path + ": cannot open the values file");
  std::vector<std::pair<double, double>> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    std::string a, b, extra;
    if (!(s >> a)) continue;  // blank
    char* end = nullptr;
    if (!(s >> b) || (s >> extra))
      return Result<std::vector<std::pair<double, double>>>::Error(
          path + ":" + std::to_string(number) + ": expected 2 values (t value)");
    const double t = std::strtod(a.c_str(), &end);
    const bool t_ok = *end == '\0';
    const double v = std::strtod(b.c_str(), &end);
    if (!t_ok || *end != '\0' || !std::isfinite(t) || !std::isfinite(v))
      return Result<std::vector<std::pair<double, double>>>::Error(
          path + ":" + std::to_string(number) + ": field " + (t_ok ? "2 (value)" : "1 (t)") +
          " is not a finite number");
    out.emplace_back(t, v);
  }
  return out;
}

// Per-frame errors of `est_path` against `gt`, by evo's association; the stamps of the
// evaluated frames go to `stamps` when given.
Result<std::vector<PoseError>> Evaluate(const std::string& est_path, const Trajectory& gt,
                                        const std::string& gt_path, double t_max_diff,
                                        std::vector<double>* stamps, size_t* num_est) {
  auto est = io::ReadTrajectory(est_path, io::TrajectoryFormat::kTum);
  if (!est.ok()) return est.status();
  if (num_est) *num_est = est->size();
  auto a = Associate(gt, *est, t_max_diff);
  if (!a.ok()) return Result<std::vector<PoseError>>::Error(est_path + " against " + gt_path + ": " + a.message());
  std::vector<PoseError> errors;
  for (size_t k = 0; k < a->size(); ++k) {
    errors.push_back(ComputePoseError(est->poses[a->est_ids[k]], gt.poses[a->ref_ids[k]]));
    if (stamps) stamps->push_back(est->stamps[a->est_ids[k]]);
  }
  return errors;
}

Status WriteText(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Status::Error(tmp.string() + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) return Status::Error(tmp.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Status::Error(path.string() + ": cannot rename the temporary file: " + ec.message());
  return Status::Ok();
}

std::string Full(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

}  // namespace

Status ResultsOptions::Check() const {
  if (!(t_max_diff_s >= 0)) return Status::Error("t_max_diff must be >= 0 s");
  return Status::Ok();
}

Result<std::vector<SequenceResult>> LoadResults(const std::string& dataset_root, const std::string& results_dir,
                                                const ResultsOptions& options, Progress* progress) {
  using Out = std::vector<SequenceResult>;
  CAMLOC_RETURN_IF_ERROR(options.Check());
  std::error_code ec;
  if (!fs::is_directory(results_dir, ec)) return Result<Out>::Error(results_dir + ": not a results directory");
  if (!fs::is_directory(dataset_root, ec)) return Result<Out>::Error(dataset_root + ": not a dataset directory");

  // <source>/<training>/<method>/<G>/<name>.tum, .iter<n>.tum, .values.txt
  static const std::regex kIter(R"((.+)\.iter([0-9]+)\.tum)");
  static const std::regex kValues(R"((.+)\.values\.txt)");
  static const std::regex kSpread(R"((.+)\.spread\.txt)");
  static const std::regex kFinal(R"((.+)\.tum)");
  std::map<std::string, Found> found;  // keyed by the relative path without suffix
  for (auto it = fs::recursive_directory_iterator(results_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file()) continue;
    const fs::path rel = fs::relative(it->path(), results_dir);
    std::vector<std::string> parts;
    for (const auto& p : rel) parts.push_back(p.string());
    if (parts.size() != 5) continue;  // not of the convention (tables/, notes)
    const std::string& name = parts[4];
    std::smatch m;
    std::string stem;
    int iteration = 0;
    bool is_values = false, is_spread = false;
    if (std::regex_match(name, m, kIter)) {
      stem = m[1];
      iteration = std::stoi(m[2]);
      if (iteration < 1) return Result<Out>::Error(it->path().string() + ": iterations are numbered from 1");
    } else if (std::regex_match(name, m, kValues)) {
      stem = m[1];
      is_values = true;
    } else if (std::regex_match(name, m, kSpread)) {
      stem = m[1];
      is_spread = true;
    } else if (std::regex_match(name, m, kFinal)) {
      stem = m[1];
    } else {
      continue;
    }
    const std::string key = parts[0] + "/" + parts[1] + "/" + parts[2] + "/" + parts[3] + "/" + stem;
    Found& f = found[key];
    f.source = parts[0];
    f.training = parts[1];
    f.method = parts[2];
    f.sequence = parts[3] + "/" + stem;
    if (iteration > 0) {
      if (f.iterations.size() < size_t(iteration)) f.iterations.resize(iteration);
      f.iterations[iteration - 1] = it->path();
    } else if (is_values) {
      f.values = it->path();
    } else if (is_spread) {
      f.spread = it->path();
    } else {
      f.estimate = it->path();
    }
  }
  if (ec) return Result<Out>::Error(results_dir + ": cannot list: " + ec.message());

  Out out;
  std::map<std::string, Trajectory> gt_cache;
  int64_t done = 0;
  for (auto& [key, f] : found) {
    if (progress) {
      if (progress->Cancelled()) return Result<Out>::Error("cancelled");
      progress->Report(done++, static_cast<int64_t>(found.size()), "evaluating " + key);
    }
    if (f.estimate.empty())
      return Result<Out>::Error(results_dir + "/" + key + ".tum: missing (iteration or values files exist for it)");
    for (size_t n = 0; n < f.iterations.size(); ++n)
      if (f.iterations[n].empty())
        return Result<Out>::Error(results_dir + "/" + key + ".iter" + std::to_string(n + 1) +
                                  ".tum: missing (a later iteration exists)");
    SequenceResult r;
    r.source = f.source;
    r.training = f.training;
    r.method = f.method;
    r.sequence = f.sequence;
    r.estimate_path = f.estimate.string();
    r.ground_truth_path = (fs::path(dataset_root) / f.sequence / "poses.tum").string();
    auto cached = gt_cache.find(r.ground_truth_path);
    if (cached == gt_cache.end()) {
      if (!fs::exists(r.ground_truth_path, ec))
        return Result<Out>::Error(r.ground_truth_path + ": ground truth for " + r.estimate_path + " not found");
      auto gt = io::ReadTrajectory(r.ground_truth_path, io::TrajectoryFormat::kTum);
      if (!gt.ok()) return gt.status();
      cached = gt_cache.emplace(r.ground_truth_path, std::move(*gt)).first;
    }
    const Trajectory& gt = cached->second;
    r.num_ground_truth = gt.size();
    auto errors = Evaluate(r.estimate_path, gt, r.ground_truth_path, options.t_max_diff_s, &r.stamps, &r.num_estimates);
    if (!errors.ok()) return errors.status();
    r.errors = std::move(*errors);
    for (const fs::path& p : f.iterations) {
      auto it_errors = Evaluate(p.string(), gt, r.ground_truth_path, options.t_max_diff_s, nullptr, nullptr);
      if (!it_errors.ok()) return it_errors.status();
      r.iterations.push_back(std::move(*it_errors));
    }
    // Each evaluated frame takes the value (spread) with the nearest stamp within t_max_diff.
    const auto read_per_frame = [&](const fs::path& path, std::vector<double>* v, std::vector<double>* e) -> Status {
      if (path.empty()) return Status::Ok();
      auto values = ReadValues(path.string());
      if (!values.ok()) return values.status();
      std::vector<double> vt;
      for (const auto& tv : *values) vt.push_back(tv.first);
      const auto m = MatchingTimeIndices(r.stamps, vt, options.t_max_diff_s);
      for (size_t k = 0; k < m.first.size(); ++k) {
        v->push_back((*values)[m.second[k]].second);
        e->push_back(r.errors[m.first[k]].trans_m);
      }
      return Status::Ok();
    };
    CAMLOC_RETURN_IF_ERROR(read_per_frame(f.values, &r.values, &r.value_errors_m));
    CAMLOC_RETURN_IF_ERROR(read_per_frame(f.spread, &r.spreads, &r.spread_errors_m));
    out.push_back(std::move(r));
  }
  if (progress) progress->Report(done, static_cast<int64_t>(found.size()), "evaluated");
  if (out.empty())
    return Result<Out>::Error(results_dir +
                              ": no estimates found; expected <source>/<training>/<method>/G<i>/<sequence>.tum");
  return out;
}

std::vector<TableEntry> ToTableEntries(const std::vector<SequenceResult>& results) {
  std::vector<TableEntry> entries;
  for (const SequenceResult& r : results) {
    TableEntry e;
    e.source = r.source;
    e.training = r.training;
    e.method = r.method;
    e.errors = r.errors;
    e.iterations = r.iterations;
    entries.push_back(std::move(e));
  }
  return entries;
}

namespace {
// Pools a per-frame score and the frames' E_trans per (source, training, method).
std::vector<ValueHeadRow> AnalyzePooled(const std::vector<SequenceResult>& results, const ValueHeadOptions& options,
                                        std::vector<double> SequenceResult::*score,
                                        std::vector<double> SequenceResult::*errors) {
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<std::vector<double>, std::vector<double>>> pooled;
  for (const SequenceResult& r : results) {
    if ((r.*score).empty()) continue;
    auto& p = pooled[{r.source, r.training, r.method}];
    p.first.insert(p.first.end(), (r.*score).begin(), (r.*score).end());
    p.second.insert(p.second.end(), (r.*errors).begin(), (r.*errors).end());
  }
  std::vector<ValueHeadRow> rows;
  for (const auto& [key, p] : pooled) {
    ValueHeadRow row;
    std::tie(row.source, row.training, row.method) = key;
    row.report = AnalyzeValueHead(p.first, p.second, options);
    rows.push_back(std::move(row));
  }
  return rows;
}
}  // namespace

std::vector<ValueHeadRow> AnalyzeValueHeads(const std::vector<SequenceResult>& results,
                                            const ValueHeadOptions& options) {
  return AnalyzePooled(results, options, &SequenceResult::values, &SequenceResult::value_errors_m);
}

ValueHeadOptions StartSpreadOptions(double failure_trans_m, double spread_threshold_m) {
  ValueHeadOptions o;
  o.failure_trans_m = failure_trans_m;
  o.value_threshold = spread_threshold_m;
  o.higher_value_means_worse = true;
  return o;
}

std::vector<ValueHeadRow> AnalyzeStartSpreads(const std::vector<SequenceResult>& results,
                                              const ValueHeadOptions& options) {
  return AnalyzePooled(results, options, &SequenceResult::spreads, &SequenceResult::spread_errors_m);
}

std::string FormatValueHeadCsv(const std::vector<ValueHeadRow>& rows) {
  std::ostringstream s;
  s << "source,training,method,frames,failures,flagged,detected,false_alarms,spearman,detection_rate,"
       "false_alarm_rate,precision,auc\n";
  for (const ValueHeadRow& r : rows) {
    const ValueHeadReport& v = r.report;
    s << r.source << "," << r.training << "," << r.method << "," << v.num_frames << "," << v.num_failures << ","
      << v.num_flagged << "," << v.num_detected << "," << v.num_false_alarms << "," << Full(v.spearman) << ","
      << Full(v.detection_rate) << "," << Full(v.false_alarm_rate) << "," << Full(v.precision) << ","
      << Full(v.auc) << "\n";
  }
  return s.str();
}

Result<std::vector<std::string>> WriteTables(const std::string& out_dir, const std::vector<SequenceResult>& results,
                                             const TableOptions& table_options,
                                             const ValueHeadOptions& value_options,
                                             const ValueHeadOptions& spread_options) {
  using Out = std::vector<std::string>;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return Result<Out>::Error(out_dir + ": cannot create the output directory: " + ec.message());
  const std::vector<TableEntry> entries = ToTableEntries(results);
  const std::vector<TableRow> rows = BuildPaperTable(entries, table_options);
  std::vector<std::pair<std::string, std::string>> files{
      {"paper_table.md", "Statistic per cell: " + ToString(table_options.statistic) + " over frames.\n\n" +
                             FormatMarkdown(rows, table_options)},
      {"paper_table.csv", FormatCsv(rows, table_options)}};
  const auto iterations = BuildIterationTable(entries, table_options);
  if (!iterations.empty()) {
    files.emplace_back("iterations.md", "Median over frames after each iteration.\n\n" +
                                            FormatIterationMarkdown(iterations, table_options));
    files.emplace_back("iterations.csv", FormatIterationCsv(iterations, table_options));
  }
  const auto heads = AnalyzeValueHeads(results, value_options);
  if (!heads.empty()) files.emplace_back("value_head.csv", FormatValueHeadCsv(heads));
  const auto spreads = AnalyzeStartSpreads(results, spread_options);
  if (!spreads.empty()) files.emplace_back("start_agreement.csv", FormatValueHeadCsv(spreads));
  Out written;
  for (const auto& [name, text] : files) {
    const fs::path p = fs::path(out_dir) / name;
    CAMLOC_RETURN_IF_ERROR(WriteText(p, text));
    written.push_back(p.string());
  }
  return written;
}

}  // namespace camloc::eval
