#include "core/eval/paper_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "core/base/enum_names.h"

namespace camloc::eval {
namespace {

using Key = std::tuple<std::string, std::string, std::string>;  // source, training, method

size_t OrderIndex(const std::vector<std::string>& known, const std::string& name) {
  const auto it = std::find(known.begin(), known.end(), name);
  return static_cast<size_t>(it - known.begin());  // unknown names: known.size()
}

bool KeyLess(const Key& a, const Key& b) {
  const auto ka = std::make_tuple(OrderIndex(PaperSources(), std::get<0>(a)), std::get<0>(a), std::get<1>(a),
                                  OrderIndex(PaperMethods(), std::get<2>(a)), std::get<2>(a));
  const auto kb = std::make_tuple(OrderIndex(PaperSources(), std::get<0>(b)), std::get<0>(b), std::get<1>(b),
                                  OrderIndex(PaperMethods(), std::get<2>(b)), std::get<2>(b));
  return ka < kb;
}

double Pick(const Statistics& s, TableStatistic stat) {
  switch (stat) {
    case TableStatistic::kMean: return s.mean;
    case TableStatistic::kMedian: return s.median;
    case TableStatistic::kRmse: return s.rmse;
  }
  return s.mean;
}

std::string Fixed(double v, int precision) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", precision, v);
  return buf;
}

std::string Full(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string MdField(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string LengthUnit(const TableOptions& o) { return o.centimetres ? "cm" : "m"; }

std::vector<std::string> Header(const TableOptions& o) {
  const std::string u = LengthUnit(o);
  return {"Source", "Training", "Method", "Frames", "E_trans (" + u + ")", "E_rotation (deg)",
          "E_x (" + u + ")", "E_y (" + u + ")", "E_z (" + u + ")", "E_roll (deg)", "E_pitch (deg)",
          "E_yaw (deg)"};
}

std::vector<double> Values(const TableRow& r) {
  return {r.trans, r.rot_deg, r.x, r.y, r.z, r.roll, r.pitch, r.yaw};
}

// Entries grouped by key, frames pooled, in table order.
std::vector<std::pair<Key, const TableEntry*>> Sorted(const std::vector<TableEntry>& entries) {
  std::vector<std::pair<Key, const TableEntry*>> v;
  for (const TableEntry& e : entries) v.emplace_back(Key{e.source, e.training, e.method}, &e);
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return KeyLess(a.first, b.first); });
  return v;
}

}  // namespace

const std::vector<std::string>& PaperSources() {
  static const std::vector<std::string> k{"SPST", "SPDT", "SPDTDC", "DPDT", "ALL"};
  return k;
}

const std::vector<std::string>& PaperMethods() {
  static const std::vector<std::string> k{"enforcenet", "poseregression", "nmi"};
  return k;
}

constexpr EnumName<TableStatistic> kStatisticNames[] = {
    {TableStatistic::kMean, "mean"}, {TableStatistic::kMedian, "median"}, {TableStatistic::kRmse, "rmse"}};

std::string ToString(TableStatistic s) { return NameOf(kStatisticNames, s); }

std::vector<TableRow> BuildPaperTable(const std::vector<TableEntry>& entries, const TableOptions& options) {
  const double len = options.centimetres ? 100.0 : 1.0;
  std::vector<TableRow> rows;
  const auto sorted = Sorted(entries);
  for (size_t i = 0; i < sorted.size();) {
    std::vector<PoseError> pooled;
    size_t j = i;
    for (; j < sorted.size() && sorted[j].first == sorted[i].first; ++j)
      pooled.insert(pooled.end(), sorted[j].second->errors.begin(), sorted[j].second->errors.end());
    const FrameErrorSummary s = SummarizeFrameErrors(pooled);
    TableRow r;
    std::tie(r.source, r.training, r.method) = sorted[i].first;
    r.num_frames = s.num_frames;
    const auto nan = std::numeric_limits<double>::quiet_NaN();
    auto pick = [&](const Statistics& st, double scale) { return st.count ? Pick(st, options.statistic) * scale : nan; };
    r.trans = pick(s.trans_m, len);
    r.rot_deg = pick(s.rot_deg, 1.0);
    r.x = pick(s.abs_x_m, len);
    r.y = pick(s.abs_y_m, len);
    r.z = pick(s.abs_z_m, len);
    r.roll = pick(s.abs_roll_deg, 1.0);
    r.pitch = pick(s.abs_pitch_deg, 1.0);
    r.yaw = pick(s.abs_yaw_deg, 1.0);
    rows.push_back(r);
    i = j;
  }
  return rows;
}

std::string FormatMarkdown(const std::vector<TableRow>& rows, const TableOptions& options) {
  std::ostringstream s;
  const auto header = Header(options);
  s << "|";
  for (const auto& h : header) s << " " << h << " |";
  s << "\n|";
  for (size_t i = 0; i < header.size(); ++i) s << (i < 3 ? " --- |" : " ---: |");
  s << "\n";
  for (const TableRow& r : rows) {
    s << "| " << MdField(r.source) << " | " << MdField(r.training) << " | " << MdField(r.method) << " | "
      << r.num_frames << " |";
    for (double v : Values(r)) s << " " << Fixed(v, options.precision) << " |";
    s << "\n";
  }
  return s.str();
}

std::string FormatCsv(const std::vector<TableRow>& rows, const TableOptions& options) {
  std::ostringstream s;
  const auto header = Header(options);
  for (size_t i = 0; i < header.size(); ++i) s << (i ? "," : "") << CsvField(header[i]);
  s << "\n";
  for (const TableRow& r : rows) {
    s << CsvField(r.source) << "," << CsvField(r.training) << "," << CsvField(r.method) << "," << r.num_frames;
    for (double v : Values(r)) s << "," << Full(v);
    s << "\n";
  }
  return s.str();
}

std::vector<IterationRow> BuildIterationTable(const std::vector<TableEntry>& entries, const TableOptions& options) {
  const double len = options.centimetres ? 100.0 : 1.0;
  std::vector<IterationRow> rows;
  const auto sorted = Sorted(entries);
  for (size_t i = 0; i < sorted.size();) {
    std::vector<std::vector<PoseError>> pooled;
    size_t j = i;
    for (; j < sorted.size() && sorted[j].first == sorted[i].first; ++j) {
      const auto& its = sorted[j].second->iterations;
      if (pooled.size() < its.size()) pooled.resize(its.size());
      for (size_t k = 0; k < its.size(); ++k) pooled[k].insert(pooled[k].end(), its[k].begin(), its[k].end());
    }
    if (!pooled.empty()) {
      IterationRow r;
      std::tie(r.source, r.training, r.method) = sorted[i].first;
      for (const auto& frames : pooled) {
        const auto nan = std::numeric_limits<double>::quiet_NaN();
        if (frames.empty()) {
          r.median_trans.push_back(nan);
          r.median_rot_deg.push_back(nan);
          continue;
        }
        r.median_trans.push_back(Median(ErrorColumnValues(frames, ErrorColumn::kTransM)) * len);
        r.median_rot_deg.push_back(Median(ErrorColumnValues(frames, ErrorColumn::kRotDeg)));
      }
      rows.push_back(std::move(r));
    }
    i = j;
  }
  return rows;
}

std::string FormatIterationMarkdown(const std::vector<IterationRow>& rows, const TableOptions& options) {
  size_t n = 0;
  for (const auto& r : rows) n = std::max(n, r.median_trans.size());
  const std::string u = LengthUnit(options);
  std::ostringstream s;
  s << "| Source | Training | Method |";
  for (size_t k = 0; k < n; ++k) s << " it " << k + 1 << " E_trans (" << u << ") | it " << k + 1 << " E_rotation (deg) |";
  s << "\n| --- | --- | --- |";
  for (size_t k = 0; k < 2 * n; ++k) s << " ---: |";
  s << "\n";
  for (const auto& r : rows) {
    s << "| " << MdField(r.source) << " | " << MdField(r.training) << " | " << MdField(r.method) << " |";
    for (size_t k = 0; k < n; ++k) {
      if (k < r.median_trans.size())
        s << " " << Fixed(r.median_trans[k], options.precision) << " | " << Fixed(r.median_rot_deg[k], options.precision)
          << " |";
      else
        s << "  |  |";
    }
    s << "\n";
  }
  return s.str();
}

std::string FormatIterationCsv(const std::vector<IterationRow>& rows, const TableOptions& options) {
  std::ostringstream s;
  s << "source,training,method,iteration,median_trans_" << LengthUnit(options) << ",median_rot_deg\n";
  for (const auto& r : rows)
    for (size_t k = 0; k < r.median_trans.size(); ++k)
      s << CsvField(r.source) << "," << CsvField(r.training) << "," << CsvField(r.method) << "," << k + 1 << ","
        << Full(r.median_trans[k]) << "," << Full(r.median_rot_deg[k]) << "\n";
  return s.str();
}

}  // namespace camloc::eval
