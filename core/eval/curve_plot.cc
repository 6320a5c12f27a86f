#include "core/eval/curve_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "core/io/image_io.h"

namespace camloc::eval {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    out.push_back(cell);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::string FormatTick(double v, double step) {
  char buf[32];
  const double a = std::abs(step);
  if (a >= 1000 && std::abs(v) >= 10000) std::snprintf(buf, sizeof buf, "%.0fk", v / 1000.0);
  else if (a >= 1) std::snprintf(buf, sizeof buf, "%.0f", v);
  else {
    const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(a) + 1e-9)), 1, 6);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

}  // namespace

Result<Curve> ReadCurveCsv(const std::string& path, const std::string& x_column, const std::string& y_column,
                           const std::string& label) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + ": empty file, expected a header row");
  const std::vector<std::string> header = SplitCsv(line);
  auto find = [&](const std::string& name) -> int {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int xi = find(x_column), yi = find(y_column);
  if (xi < 0 || yi < 0) {
    std::string columns;
    for (const auto& h : header) columns += (columns.empty() ? "" : ", ") + h;
    return Status::Error(path + ":1: no column '" + (xi < 0 ? x_column : y_column) + "' (columns: " + columns +
                         ")");
  }
  Curve c;
  c.label = label;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = SplitCsv(line);
    const int need = std::max(xi, yi);
    if (static_cast<int>(f.size()) <= need)
      return Status::Error(path + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                           " fields, expected " + std::to_string(header.size()));
    double x, y;
    if (!ParseDouble(f[xi], &x))
      return Status::Error(path + ":" + std::to_string(line_no) + ": field '" + x_column + "' is not a number: '" +
                           f[xi] + "'");
    if (!ParseDouble(f[yi], &y))
      return Status::Error(path + ":" + std::to_string(line_no) + ": field '" + y_column + "' is not a number: '" +
                           f[yi] + "'");
    c.x.push_back(x);
    c.y.push_back(y);
  }
  if (c.x.empty()) return Status::Error(path + ": no data rows after the header");
  return c;
}

Status PlotOptions::Check() const {
  if (width < 200 || height < 150)
    return Status::Error("plot size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is too small (at least 200x150)");
  return Status::Ok();
}

AxisRange NiceRange(double lo, double hi, int target_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = std::max(std::abs(hi) * 0.1, 1e-6);
    lo -= pad;
    hi += pad;
  }
  const double raw = (hi - lo) / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  AxisRange r;
  r.step = step;
  r.lo = std::floor(lo / step + 1e-9) * step;
  r.hi = std::ceil(hi / step - 1e-9) * step;
  return r;
}

cv::Scalar CurveColor(size_t i) {
  static const cv::Scalar kColors[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                       {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};
  return kColors[i % (sizeof kColors / sizeof kColors[0])];
}

Result<cv::Mat> RenderCurvePlot(const std::vector<Curve>& curves, const PlotOptions& o) {
  CAMLOC_RETURN_IF_ERROR(o.Check());
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  size_t points = 0;
  for (const Curve& c : curves) {
    if (c.x.size() != c.y.size())
      return Status::Error("curve '" + c.label + "' has " + std::to_string(c.x.size()) + " x values and " +
                           std::to_string(c.y.size()) + " y values");
    for (size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) continue;
      if (o.log_y && c.y[i] <= 0)
        return Status::Error("curve '" + c.label + "': y = " + std::to_string(c.y[i]) +
                             " cannot be drawn on a logarithmic axis");
      const double y = o.log_y ? std::log10(c.y[i]) : c.y[i];
      xmin = std::min(xmin, c.x[i]);
      xmax = std::max(xmax, c.x[i]);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
      ++points;
    }
  }
  if (points == 0) return Status::Error("nothing to plot: no finite point in any curve");

  const AxisRange xr = NiceRange(xmin, xmax, 8);
  const AxisRange yr = o.log_y ? AxisRange{std::floor(ymin), std::max(std::ceil(ymax), std::floor(ymin) + 1), 1.0}
                               : NiceRange(ymin, ymax, 6);
  cv::Mat img(o.height, o.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 20, top = o.title.empty() ? 20 : 46, bottom = 60;
  const cv::Rect area(left, top, o.width - left - right, o.height - top - bottom);
  auto px = [&](double x) { return area.x + (x - xr.lo) / (xr.hi - xr.lo) * area.width; };
  auto py = [&](double y) { return area.y + area.height - (y - yr.lo) / (yr.hi - yr.lo) * area.height; };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);

  for (double x = xr.lo; x <= xr.hi + xr.step * 1e-6; x += xr.step) {
    const int X = static_cast<int>(std::lround(px(x)));
    cv::line(img, {X, area.y}, {X, area.y + area.height}, grid, 1);
    const std::string t = FormatTick(x, xr.step);
    int base = 0;
    const cv::Size ts = cv::getTextSize(t, font, 0.42, 1, &base);
    cv::putText(img, t, {X - ts.width / 2, area.y + area.height + 18}, font, 0.42, ink, 1, cv::LINE_AA);
  }
  for (double y = yr.lo; y <= yr.hi + yr.step * 1e-6; y += yr.step) {
    const int Y = static_cast<int>(std::lround(py(y)));
    cv::line(img, {area.x, Y}, {area.x + area.width, Y}, grid, 1);
    std::string t = o.log_y ? ("1e" + FormatTick(y, 1.0)) : FormatTick(y, yr.step);
    int base = 0;
    const cv::Size ts = cv::getTextSize(t, font, 0.42, 1, &base);
    cv::putText(img, t, {area.x - ts.width - 6, Y + ts.height / 2}, font, 0.42, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, area, ink, 1);

  for (size_t ci = 0; ci < curves.size(); ++ci) {
    const Curve& c = curves[ci];
    std::vector<cv::Point> poly;
    auto flush = [&] {
      if (poly.size() >= 2) cv::polylines(img, poly, false, CurveColor(ci), 2, cv::LINE_AA);
      if (poly.size() == 1) cv::circle(img, poly[0], 3, CurveColor(ci), cv::FILLED, cv::LINE_AA);
      poly.clear();
    };
    for (size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.x[i]) || !std::isfinite(c.y[i])) {
        flush();
        continue;
      }
      const double y = o.log_y ? std::log10(c.y[i]) : c.y[i];
      poly.emplace_back(static_cast<int>(std::lround(px(c.x[i]))), static_cast<int>(std::lround(py(y))));
    }
    flush();
  }

  // Legend, top right inside the plot area.
  int ly = area.y + 18;
  for (size_t ci = 0; ci < curves.size(); ++ci) {
    if (curves[ci].label.empty()) continue;
    int base = 0;
    const cv::Size ts = cv::getTextSize(curves[ci].label, font, 0.5, 1, &base);
    const int lx = area.x + area.width - ts.width - 50;
    cv::line(img, {lx, ly - 5}, {lx + 30, ly - 5}, CurveColor(ci), 2, cv::LINE_AA);
    cv::putText(img, curves[ci].label, {lx + 38, ly}, font, 0.5, ink, 1, cv::LINE_AA);
    ly += 22;
  }
  if (!o.title.empty()) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(o.title, font, 0.6, 1, &base);
    cv::putText(img, o.title, {(o.width - ts.width) / 2, 28}, font, 0.6, ink, 1, cv::LINE_AA);
  }
  if (!o.x_label.empty()) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(o.x_label, font, 0.5, 1, &base);
    cv::putText(img, o.x_label, {area.x + (area.width - ts.width) / 2, o.height - 14}, font, 0.5, ink, 1,
                cv::LINE_AA);
  }
  if (!o.y_label.empty()) {
    int base = 0;
    const cv::Size ts = cv::getTextSize(o.y_label, font, 0.5, 1, &base);
    cv::Mat label(ts.height + base + 6, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(label, o.y_label, {2, ts.height + 2}, font, 0.5, ink, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, area.y + (area.height - rotated.rows) / 2);
    if (rotated.cols < left - 44 && y0 + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(4, y0, rotated.cols, rotated.rows)));
  }
  return img;
}

Status WriteCurvePlot(const std::vector<Curve>& curves, const PlotOptions& options, const std::string& path) {
  auto img = RenderCurvePlot(curves, options);
  if (!img.ok()) return img.status();
  return io::WriteImage(path, *img);
}

}  // namespace camloc::eval
