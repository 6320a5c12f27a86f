// Reading a results directory into paper-table inputs.
//
// Result-file convention (one estimate per test sequence, mirroring the dataset layout):
//
//   DIR/<source>/<training>/<method>/G<i>/T<t>_J<j>_K<k>.tum
//       the method's final world_from_camera estimates (TUM: t tx ty tz qx qy qz qw),
//       evaluated against ROOT/G<i>/T<t>_J<j>_K<k>/poses.tum.
//   DIR/<source>/<training>/<method>/G<i>/T<t>_J<j>_K<k>.iter<n>.tum      (optional)
//       the estimates after iteration n (1, 2, ...) of an iterative method.
//   DIR/<source>/<training>/<method>/G<i>/T<t>_J<j>_K<k>.values.txt       (optional)
//       the value head's output, one "t value" line per frame ('#' comments).
//   DIR/<source>/<training>/<method>/G<i>/T<t>_J<j>_K<k>.spread.txt       (optional)
//       a multi-start run's spread (camloc-cli localize --starts): one "t metres" line per
//       frame, the median distance of the other starts' ends from the estimate.
//
// <source> is a setting (SPST, SPDT, SPDTDC, DPDT, ALL), <training> the training set
// ("pure", "mix", or "-" / any name), <method> enforcenet, poseregression, nmi or another.
// Estimates are paired with ground truth by evo's timestamp association
// (trajectory_metrics.h, t_max_diff) and not aligned: the errors are absolute, per frame,
// in the ground-truth camera frame (frame_errors.h).
#pragma once

#include <string>
#include <vector>

#include "core/base/progress.h"
#include "core/base/status.h"
#include "core/eval/frame_errors.h"
#include "core/eval/paper_table.h"

namespace camloc::eval {

struct ResultsOptions {
  double t_max_diff_s = 0.01;  // association tolerance, seconds
  Status Check() const;
};

// The evaluation of one estimate file.
struct SequenceResult {
  std::string source, training, method;
  std::string sequence;        // "G1/T1_J2_K3"
  std::string estimate_path;
  std::string ground_truth_path;
  size_t num_estimates = 0;    // poses in the estimate file
  size_t num_ground_truth = 0; // poses in poses.tum
  std::vector<double> stamps;  // of the evaluated (associated) frames, seconds
  std::vector<PoseError> errors;                    // final, per evaluated frame
  std::vector<std::vector<PoseError>> iterations;   // per iteration file, in order 1, 2, ...
  std::vector<double> values;  // value head output per evaluated frame; empty when absent
  std::vector<double> value_errors_m;  // E_trans of the frames that have a value
  std::vector<double> spreads;          // start spread per evaluated frame (m); empty when absent
  std::vector<double> spread_errors_m;  // E_trans of the frames that have a spread
};

// Evaluates every estimate found under `results_dir` against the ground truth under
// `dataset_root`. Fails on the first unreadable file, a missing poses.tum, or an estimate
// without a single matching timestamp, naming the file. Returns sequences in path order.
Result<std::vector<SequenceResult>> LoadResults(const std::string& dataset_root, const std::string& results_dir,
                                                const ResultsOptions& options = {}, Progress* progress = nullptr);

// One TableEntry per sequence result (BuildPaperTable pools sequences of a key).
std::vector<TableEntry> ToTableEntries(const std::vector<SequenceResult>& results);

// Value-head analysis per (source, training, method) over the frames that have values.
struct ValueHeadRow {
  std::string source, training, method;
  ValueHeadReport report;
};
std::vector<ValueHeadRow> AnalyzeValueHeads(const std::vector<SequenceResult>& results,
                                            const ValueHeadOptions& options = {});
std::string FormatValueHeadCsv(const std::vector<ValueHeadRow>& rows);

// The same analysis of the multi-start spread, a score that grows with the expected error:
// flagged when the spread exceeds `spread_threshold_m`.
ValueHeadOptions StartSpreadOptions(double failure_trans_m = 0.20, double spread_threshold_m = 0.10);
std::vector<ValueHeadRow> AnalyzeStartSpreads(const std::vector<SequenceResult>& results,
                                              const ValueHeadOptions& options = StartSpreadOptions());

// Writes paper_table.md / .csv, iterations.md / .csv (when any iterations exist),
// value_head.csv (when any values exist) and start_agreement.csv (when any spreads exist)
// into `out_dir` (created). Returns the paths written.
Result<std::vector<std::string>> WriteTables(const std::string& out_dir, const std::vector<SequenceResult>& results,
                                             const TableOptions& table_options = {},
                                             const ValueHeadOptions& value_options = {},
                                             const ValueHeadOptions& spread_options = StartSpreadOptions());

}  // namespace camloc::eval
