// Tables in the form of the EnforceNet paper: one row per (source, training, method) with
// the per-frame error columns, plus a table of per-iteration median errors.
//
// The builder works on plain inputs (per-frame PoseErrors keyed by source, training and
// method) so that it does not depend on how results are stored; results.h reads them from
// a results directory.
#pragma once

#include <string>
#include <vector>

#include "core/eval/frame_errors.h"
#include "core/geometry/pose.h"

namespace camloc::eval {

// The evaluation settings of the paper, in table order.
//  SPST   single position, single trajectory
//  SPDT   single position, different trajectories (training "pure" or "mix")
//  SPDTDC single position, different trajectories, different cameras
//  DPDT   different positions, different trajectories
//  ALL    every sequence
const std::vector<std::string>& PaperSources();
// The methods compared, in table order.
const std::vector<std::string>& PaperMethods();  // enforcenet, poseregression, nmi

// Per-frame errors of one method on one source with one training set.
struct TableEntry {
  std::string source;    // "SPST", "SPDT", ... (free text; known names sort first)
  std::string training;  // training set, e.g. "pure", "mix"; "-" when not applicable
  std::string method;    // "enforcenet", "poseregression", "nmi", ...
  std::vector<PoseError> errors;  // final per-frame errors
  // Optional: errors after each iteration of an iterative method; iterations[k] holds the
  // per-frame errors after iteration k + 1 (iteration 0, the initial guess, may be given
  // as iterations[0] when the producer counts it; the table just numbers them from 1).
  std::vector<std::vector<PoseError>> iterations;
};

enum class TableStatistic { kMean, kMedian, kRmse };
std::string ToString(TableStatistic s);  // "mean", "median", "rmse"

struct TableOptions {
  TableStatistic statistic = TableStatistic::kMean;  // how a cell summarises the frames
  int precision = 3;                                 // decimals in Markdown (CSV keeps full precision)
  bool centimetres = false;                          // translation columns in cm instead of m
};

// One table row: the chosen statistic of each error column.
struct TableRow {
  std::string source, training, method;
  size_t num_frames = 0;
  double trans = 0, rot_deg = 0;            // E_trans (m or cm), E_rotation (deg)
  double x = 0, y = 0, z = 0;               // |E_x|, |E_y|, |E_z| (m or cm)
  double roll = 0, pitch = 0, yaw = 0;      // |E_roll|, |E_pitch|, |E_yaw| (deg)
};

// Groups entries with the same (source, training, method) (their frames are pooled) and
// orders the rows: known sources in PaperSources() order then others by name; within a
// source by training name; then known methods in PaperMethods() order, then others.
std::vector<TableRow> BuildPaperTable(const std::vector<TableEntry>& entries, const TableOptions& options = {});

// "| Source | Training | Method | Frames | E_trans (m) | E_rotation (deg) | E_x (m) | ... |"
std::string FormatMarkdown(const std::vector<TableRow>& rows, const TableOptions& options = {});
// Same columns, comma separated, a header line, values with 9 significant digits; fields
// with commas or quotes are quoted.
std::string FormatCsv(const std::vector<TableRow>& rows, const TableOptions& options = {});

// Per-iteration medians: for each (source, training, method) with iterations, the median
// E_trans and E_rotation after each iteration.
struct IterationRow {
  std::string source, training, method;
  std::vector<double> median_trans;    // per iteration (m or cm)
  std::vector<double> median_rot_deg;  // per iteration (deg)
};
std::vector<IterationRow> BuildIterationTable(const std::vector<TableEntry>& entries,
                                              const TableOptions& options = {});
// "| Source | Training | Method | it 1 E_trans | it 1 E_rot | it 2 ... |" (missing
// iterations left empty).
std::string FormatIterationMarkdown(const std::vector<IterationRow>& rows, const TableOptions& options = {});
// Long form: "source,training,method,iteration,median_trans_m,median_rot_deg".
std::string FormatIterationCsv(const std::vector<IterationRow>& rows, const TableOptions& options = {});

}  // namespace camloc::eval
