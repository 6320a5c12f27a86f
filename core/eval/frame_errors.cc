#include "core/eval/frame_errors.h"

#include <cmath>
#include <limits>

#include "core/base/status.h"

namespace camloc::eval {

std::vector<PoseError> ComputeFrameErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt) {
  CAMLOC_CHECK(est.size() == gt.size(), "frame errors of ", est.size(), " estimates and ", gt.size(),
               " ground-truth poses");
  std::vector<PoseError> errors;
  errors.reserve(est.size());
  for (size_t i = 0; i < est.size(); ++i) errors.push_back(ComputePoseError(est[i], gt[i]));
  return errors;
}

std::vector<double> ErrorColumnValues(const std::vector<PoseError>& errors, ErrorColumn column) {
  std::vector<double> v;
  v.reserve(errors.size());
  for (const PoseError& e : errors) {
    switch (column) {
      case ErrorColumn::kTransM: v.push_back(e.trans_m); break;
      case ErrorColumn::kRotDeg: v.push_back(RadToDeg(e.rot_rad)); break;
      case ErrorColumn::kRotRad: v.push_back(e.rot_rad); break;
      case ErrorColumn::kAbsXM: v.push_back(std::abs(e.trans_xyz.x())); break;
      case ErrorColumn::kAbsYM: v.push_back(std::abs(e.trans_xyz.y())); break;
      case ErrorColumn::kAbsZM: v.push_back(std::abs(e.trans_xyz.z())); break;
      case ErrorColumn::kAbsRollDeg: v.push_back(RadToDeg(std::abs(e.rpy_rad.x()))); break;
      case ErrorColumn::kAbsPitchDeg: v.push_back(RadToDeg(std::abs(e.rpy_rad.y()))); break;
      case ErrorColumn::kAbsYawDeg: v.push_back(RadToDeg(std::abs(e.rpy_rad.z()))); break;
    }
  }
  return v;
}

FrameErrorSummary SummarizeFrameErrors(const std::vector<PoseError>& errors) {
  FrameErrorSummary s;
  s.num_frames = errors.size();
  s.trans_m = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kTransM));
  s.rot_deg = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kRotDeg));
  s.rot_rad = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kRotRad));
  s.abs_x_m = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsXM));
  s.abs_y_m = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsYM));
  s.abs_z_m = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsZM));
  s.abs_roll_deg = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsRollDeg));
  s.abs_pitch_deg = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsPitchDeg));
  s.abs_yaw_deg = ComputeStatistics(ErrorColumnValues(errors, ErrorColumn::kAbsYawDeg));
  return s;
}

const Statistics& SummaryColumn(const FrameErrorSummary& s, ErrorColumn column) {
  switch (column) {
    case ErrorColumn::kTransM: return s.trans_m;
    case ErrorColumn::kRotDeg: return s.rot_deg;
    case ErrorColumn::kRotRad: return s.rot_rad;
    case ErrorColumn::kAbsXM: return s.abs_x_m;
    case ErrorColumn::kAbsYM: return s.abs_y_m;
    case ErrorColumn::kAbsZM: return s.abs_z_m;
    case ErrorColumn::kAbsRollDeg: return s.abs_roll_deg;
    case ErrorColumn::kAbsPitchDeg: return s.abs_pitch_deg;
    case ErrorColumn::kAbsYawDeg: return s.abs_yaw_deg;
  }
  return s.trans_m;
}

ValueHeadReport AnalyzeValueHead(const std::vector<double>& values,
                                 const std::vector<double>& trans_errors_m,
                                 const ValueHeadOptions& options) {
  CAMLOC_CHECK(values.size() == trans_errors_m.size(), "value head analysis of ", values.size(),
               " values and ", trans_errors_m.size(), " errors");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  ValueHeadReport r;
  r.num_frames = values.size();
  r.spearman = SpearmanCorrelation(values, trans_errors_m);

  // "Badness" score: larger means the value head expects a larger error.
  std::vector<double> badness(values.size());
  for (size_t i = 0; i < values.size(); ++i)
    badness[i] = options.higher_value_means_worse ? values[i] : -values[i];
  const double threshold = options.higher_value_means_worse ? options.value_threshold : -options.value_threshold;

  const bool has_threshold = std::isfinite(options.value_threshold);
  for (size_t i = 0; i < values.size(); ++i) {
    const bool failure = trans_errors_m[i] > options.failure_trans_m;
    const bool flagged = has_threshold && badness[i] > threshold;
    r.num_failures += failure;
    r.num_flagged += flagged;
    r.num_detected += failure && flagged;
    r.num_false_alarms += !failure && flagged;
  }
  const size_t num_good = r.num_frames - r.num_failures;
  r.detection_rate = r.num_failures && has_threshold ? double(r.num_detected) / double(r.num_failures) : kNaN;
  r.false_alarm_rate = num_good && has_threshold ? double(r.num_false_alarms) / double(num_good) : kNaN;
  r.precision = r.num_flagged ? double(r.num_detected) / double(r.num_flagged) : kNaN;

  // ROC area from the Mann-Whitney U statistic of the failures' badness ranks.
  if (r.num_failures == 0 || num_good == 0) {
    r.auc = kNaN;
  } else {
    const std::vector<double> ranks = AverageRanks(badness);
    double rank_sum = 0;
    for (size_t i = 0; i < values.size(); ++i)
      if (trans_errors_m[i] > options.failure_trans_m) rank_sum += ranks[i];
    const double nf = double(r.num_failures), ng = double(num_good);
    r.auc = (rank_sum - nf * (nf + 1) / 2) / (nf * ng);
  }
  return r;
}

}  // namespace camloc::eval
