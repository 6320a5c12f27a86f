#include "core/io/trajectory_io.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/base/enum_names.h"
#include "core/io/io_util.h"

namespace camloc::io {
namespace {

using internal::LineReader;
using internal::Quote;

constexpr const char* kTumNames[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
constexpr const char* kEurocNames[8] = {"timestamp", "p_x", "p_y", "p_z",
                                        "q_w",       "q_x", "q_y", "q_z"};
// A quaternion read from a file must be unit length within this (files written with six
// decimals are off by ~1e-6; a norm of 2 is a broken file, not rounding).
constexpr double kQuatNormTolerance = 1e-2;
// |R^T R - I| (max entry) allowed for a KITTI rotation before it is called broken.
constexpr double kRotationTolerance = 1e-3;

std::string Where(const std::string& path, int line) {
  return path + ":" + std::to_string(line) + ": ";
}

// Strips a '#' comment (TUM, KITTI times) and surrounding blanks.
std::string_view StripComment(std::string_view line) {
  const size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  return internal::Trim(line);
}

Status ParseValues(const std::string& path, int line, const std::vector<std::string_view>& tok,
                   const char* const* names, double* out) {
  for (size_t i = 0; i < tok.size(); ++i) {
    const std::string name = names ? std::string(names[i]) : "value " + std::to_string(i + 1);
    if (!internal::ParseDouble(tok[i], &out[i]))
      return Status::Error(Where(path, line) + "field " + std::to_string(i + 1) + " (" + name +
                           ") is " + Quote(tok[i]) + ", expected a number");
    if (!std::isfinite(out[i]))
      return Status::Error(Where(path, line) + "field " + std::to_string(i + 1) + " (" + name +
                           ") is " + Quote(tok[i]) + ", expected a finite number");
  }
  return Status::Ok();
}

Result<Eigen::Quaterniond> CheckedQuaternion(const std::string& path, int line, double w, double x,
                                             double y, double z) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (std::abs(n - 1.0) > kQuatNormTolerance) {
    std::ostringstream s;
    s << Where(path, line) << "quaternion has norm " << n << ", expected unit length (within "
      << kQuatNormTolerance << ")";
    return Result<Eigen::Quaterniond>::Error(s.str());
  }
  return q.normalized();
}

Status CheckIncreasing(const std::string& path, int line, const Trajectory& traj, double t) {
  if (!traj.stamps.empty() && !(t > traj.stamps.back())) {
    std::ostringstream s;
    s.precision(17);
    s << Where(path, line) << "timestamp " << t << " is not after the previous one ("
      << traj.stamps.back() << "); expected strictly increasing times";
    return Status::Error(s.str());
  }
  return Status::Ok();
}

Status NoPoses(const std::string& path, const std::string& what) {
  return Status::Error(path + ": no poses found (empty file?); expected " + what);
}

Result<Trajectory> ReadTum(const std::string& path, const std::string& text) {
  Trajectory traj;
  LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = StripComment(line);
    if (line.empty()) continue;
    const auto tok = internal::Split(line, " \t,");
    if (tok.size() != 8)
      return Result<Trajectory>::Error(Where(path, lines.line_number()) + "expected 8 values (t tx ty tz qx qy qz qw), found " +
                                       std::to_string(tok.size()));
    double v[8];
    CAMLOC_RETURN_IF_ERROR(ParseValues(path, lines.line_number(), tok, kTumNames, v));
    auto q = CheckedQuaternion(path, lines.line_number(), v[7], v[4], v[5], v[6]);
    CAMLOC_RETURN_IF_ERROR(q);
    CAMLOC_RETURN_IF_ERROR(CheckIncreasing(path, lines.line_number(), traj, v[0]));
    traj.Add(v[0], Pose(*q, Eigen::Vector3d(v[1], v[2], v[3])));
  }
  if (traj.empty()) return NoPoses(path, "TUM lines \"t tx ty tz qx qy qz qw\"");
  return traj;
}

Result<std::vector<double>> ReadTimes(const std::string& path) {
  std::string text;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &text));
  std::vector<double> times;
  LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = StripComment(line);
    if (line.empty()) continue;
    const auto tok = internal::Split(line, " \t");
    if (tok.size() != 1)
      return Result<std::vector<double>>::Error(Where(path, lines.line_number()) +
                                                "expected one time in seconds, found " +
                                                std::to_string(tok.size()) + " values");
    const char* names[1] = {"time"};
    double t;
    CAMLOC_RETURN_IF_ERROR(ParseValues(path, lines.line_number(), tok, names, &t));
    if (!times.empty() && !(t > times.back())) {
      std::ostringstream s;
      s.precision(17);
      s << Where(path, lines.line_number()) << "time " << t << " is not after the previous one ("
        << times.back() << "); expected strictly increasing times";
      return Result<std::vector<double>>::Error(s.str());
    }
    times.push_back(t);
  }
  if (times.empty()) return Result<std::vector<double>>::Error(path + ": no times found (empty file?)");
  return times;
}

Result<Trajectory> ReadKitti(const std::string& path, const std::string& text,
                             const std::string& times_path) {
  Trajectory traj;
  traj.has_stamps = false;
  LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = internal::Trim(line);
    if (line.empty() || line.front() == '#') continue;
    const auto tok = internal::Split(line, " \t");
    if (tok.size() != 12)
      return Result<Trajectory>::Error(Where(path, lines.line_number()) +
                                       "expected 12 values (3x4 matrix [R|t], row-major), found " +
                                       std::to_string(tok.size()));
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> m;
    CAMLOC_RETURN_IF_ERROR(ParseValues(path, lines.line_number(), tok, nullptr, m.data()));
    const Eigen::Matrix3d R = m.leftCols<3>();
    const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (ortho > kRotationTolerance || R.determinant() <= 0) {
      std::ostringstream s;
      s << Where(path, lines.line_number()) << "the left 3x3 block is not a rotation (|R^T R - I| = "
        << ortho << ", det = " << R.determinant() << ")";
      return Result<Trajectory>::Error(s.str());
    }
    traj.poses.push_back(Pose::FromMatrix3x4(m));
  }
  if (traj.empty()) return NoPoses(path, "KITTI lines of 12 values");
  if (!times_path.empty()) {
    auto times = ReadTimes(times_path);
    CAMLOC_RETURN_IF_ERROR(times);
    if (times->size() != traj.size())
      return Result<Trajectory>::Error(times_path + ": " + std::to_string(times->size()) +
                                       " times, but " + path + " has " +
                                       std::to_string(traj.size()) + " poses; expected one time a pose");
    traj.stamps = std::move(*times);
    traj.has_stamps = true;
  }
  return traj;
}

// EuRoC stamps are integer nanoseconds since the epoch (19 digits): split before converting
// so that seconds keep all the precision a double has.
double NanosToSeconds(int64_t ns) {
  return static_cast<double>(ns / 1000000000) + static_cast<double>(ns % 1000000000) * 1e-9;
}

Result<Trajectory> ReadEuroc(const std::string& path, const std::string& text) {
  Trajectory traj;
  LineReader lines(text);
  std::string_view line;
  while (lines.Next(&line)) {
    line = internal::Trim(line);
    if (line.empty() || line.front() == '#') continue;
    const auto tok = internal::SplitCsv(line);
    if (tok.size() < 8)
      return Result<Trajectory>::Error(
          Where(path, lines.line_number()) +
          "expected at least 8 comma-separated values (timestamp [ns], p_x, p_y, p_z, q_w, q_x, "
          "q_y, q_z), found " + std::to_string(tok.size()));
    int64_t ns;
    double t;
    if (internal::ParseInt64(tok[0], &ns)) {
      t = NanosToSeconds(ns);
    } else {
      double tns;
      if (!internal::ParseDouble(tok[0], &tns) || !std::isfinite(tns))
        return Result<Trajectory>::Error(Where(path, lines.line_number()) + "field 1 (timestamp) is " +
                                         Quote(tok[0]) + ", expected nanoseconds");
      t = tns * 1e-9;
    }
    double v[8];
    v[0] = 0;
    const std::vector<std::string_view> rest(tok.begin() + 1, tok.begin() + 8);
    CAMLOC_RETURN_IF_ERROR(ParseValues(path, lines.line_number(), rest, kEurocNames + 1, v + 1));
    auto q = CheckedQuaternion(path, lines.line_number(), v[4], v[5], v[6], v[7]);
    CAMLOC_RETURN_IF_ERROR(q);
    CAMLOC_RETURN_IF_ERROR(CheckIncreasing(path, lines.line_number(), traj, t));
    traj.Add(t, Pose(*q, Eigen::Vector3d(v[1], v[2], v[3])));
  }
  if (traj.empty()) return NoPoses(path, "EuRoC CSV rows");
  return traj;
}

Result<TrajectoryFormat> DetectFromText(const std::string& path, const std::string& text) {
  LineReader lines(text);
  std::string_view line;
  bool euroc_header = false;
  while (lines.Next(&line)) {
    const std::string_view trimmed = internal::Trim(line);
    if (trimmed.empty()) continue;
    if (trimmed.front() == '#') {
      if (trimmed.find("timestamp") != std::string_view::npos &&
          trimmed.find(',') != std::string_view::npos)
        euroc_header = true;
      continue;
    }
    const int n = lines.line_number();
    if (euroc_header || trimmed.find(',') != std::string_view::npos) {
      const auto tok = internal::SplitCsv(trimmed);
      if (tok.size() >= 8) return TrajectoryFormat::kEuroc;
      return Result<TrajectoryFormat>::Error(
          Where(path, n) + "not a trajectory: " + std::to_string(tok.size()) +
          " comma-separated values; expected at least 8 (EuRoC)");
    }
    const auto tok = internal::Split(StripComment(trimmed), " \t");
    double dummy;
    if (!tok.empty() && !internal::ParseDouble(tok[0], &dummy))
      return Result<TrajectoryFormat>::Error(Where(path, n) + "not a trajectory: the first data line starts with " +
                                             Quote(tok[0]) + ", expected a number");
    if (tok.size() == 8) return TrajectoryFormat::kTum;
    if (tok.size() == 12) return TrajectoryFormat::kKitti;
    return Result<TrajectoryFormat>::Error(
        Where(path, n) + "not a trajectory: the first data line has " + std::to_string(tok.size()) +
        " values; expected 8 (TUM), 12 (KITTI) or at least 8 comma-separated (EuRoC)");
  }
  return Result<TrajectoryFormat>::Error(path + ": empty file, expected a trajectory (TUM, KITTI or EuRoC)");
}

std::string Format17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Status WriteTum(std::ostream& out, const Trajectory& traj) {
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (size_t i = 0; i < traj.size(); ++i) {
    const Pose& p = traj.poses[i];
    const auto& t = p.translation();
    const auto& q = p.rotation();
    out << Format17(traj.stamps[i]) << ' ' << Format17(t.x()) << ' ' << Format17(t.y()) << ' '
        << Format17(t.z()) << ' ' << Format17(q.x()) << ' ' << Format17(q.y()) << ' '
        << Format17(q.z()) << ' ' << Format17(q.w()) << '\n';
  }
  return Status::Ok();
}

Status WriteKitti(std::ostream& out, const Trajectory& traj) {
  for (const Pose& p : traj.poses) {
    const Eigen::Matrix<double, 3, 4> m = p.Matrix3x4();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out << Format17(m(r, c)) << (r == 2 && c == 3 ? '\n' : ' ');
  }
  return Status::Ok();
}

Status WriteEuroc(std::ostream& out, const Trajectory& traj) {
  out << "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
         "q_RS_z []\n";
  for (size_t i = 0; i < traj.size(); ++i) {
    const double t = traj.stamps[i];
    // Whole seconds and nanoseconds apart, so that large stamps stay exact to the ns.
    const double whole = std::floor(t);
    long long ns = static_cast<long long>(whole) * 1000000000LL +
                   static_cast<long long>(std::llround((t - whole) * 1e9));
    const Pose& p = traj.poses[i];
    const auto& tr = p.translation();
    const auto& q = p.rotation();
    out << ns << ',' << Format17(tr.x()) << ',' << Format17(tr.y()) << ',' << Format17(tr.z()) << ','
        << Format17(q.w()) << ',' << Format17(q.x()) << ',' << Format17(q.y()) << ','
        << Format17(q.z()) << '\n';
  }
  return Status::Ok();
}

}  // namespace

constexpr EnumName<TrajectoryFormat> kFormatNames[] = {{TrajectoryFormat::kAuto, "auto"},
                                                       {TrajectoryFormat::kTum, "tum"},
                                                       {TrajectoryFormat::kKitti, "kitti"},
                                                       {TrajectoryFormat::kEuroc, "euroc"}};

std::string ToString(TrajectoryFormat f) { return NameOf(kFormatNames, f); }

Result<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name) {
  return ParseName(kFormatNames, name, "trajectory format");
}

Result<TrajectoryFormat> DetectTrajectoryFormat(const std::string& path) {
  std::string text;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &text));
  return DetectFromText(path, text);
}

Result<Trajectory> ReadTrajectory(const std::string& path, TrajectoryFormat format,
                                  const std::string& kitti_times_path) {
  std::string text;
  CAMLOC_RETURN_IF_ERROR(internal::ReadFileToString(path, &text));
  if (format == TrajectoryFormat::kAuto) {
    auto detected = DetectFromText(path, text);
    CAMLOC_RETURN_IF_ERROR(detected);
    format = *detected;
  }
  if (!kitti_times_path.empty() && format != TrajectoryFormat::kKitti)
    return Result<Trajectory>::Error(path + ": a times file was given, but the trajectory is " +
                                     ToString(format) + ", not KITTI");
  switch (format) {
    case TrajectoryFormat::kTum: return ReadTum(path, text);
    case TrajectoryFormat::kKitti: return ReadKitti(path, text, kitti_times_path);
    case TrajectoryFormat::kEuroc: return ReadEuroc(path, text);
    case TrajectoryFormat::kAuto: break;
  }
  return Result<Trajectory>::Error(path + ": internal: unresolved trajectory format");
}

Status WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                       TrajectoryFormat format) {
  if (format == TrajectoryFormat::kAuto) {
    const std::string ext = internal::Extension(path);
    if (ext == ".kitti") format = TrajectoryFormat::kKitti;
    else if (ext == ".csv") format = TrajectoryFormat::kEuroc;
    else format = TrajectoryFormat::kTum;
  }
  if (format != TrajectoryFormat::kKitti) {
    if (!trajectory.has_stamps)
      return Status::Error(path + ": the trajectory has no timestamps; " + ToString(format) +
                           " needs them (write KITTI instead)");
  }
  const Status valid = trajectory.Check();
  if (!valid.ok()) return Status::Error(path + ": not written: " + valid.message());
  return internal::WriteFileAtomic(path, [&](std::ostream& out) {
    switch (format) {
      case TrajectoryFormat::kTum: return WriteTum(out, trajectory);
      case TrajectoryFormat::kKitti: return WriteKitti(out, trajectory);
      case TrajectoryFormat::kEuroc: return WriteEuroc(out, trajectory);
      case TrajectoryFormat::kAuto: break;
    }
    return Status::Error(path + ": internal: unresolved trajectory format");
  });
}

}  // namespace camloc::io
