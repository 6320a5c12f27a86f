#include "core/sim/paths.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/sim/random.h"

namespace camloc::sim {

DensePath DensePath::FromWaypoints(const std::vector<Eigen::Vector2d>& wp_in, double radius, double step) {
  DensePath p;
  std::vector<Eigen::Vector2d> wp;
  for (const auto& w : wp_in)
    if (wp.empty() || (w - wp.back()).norm() > 1e-6) wp.push_back(w);
  if (wp.size() < 2) return p;
  // Polyline with rounded corners: straight parts plus quadratic Bezier arcs.
  std::vector<Eigen::Vector2d> curve;
  auto add_line = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = (curve.empty() ? 0 : 1); i <= n; ++i) curve.push_back(a + (b - a) * (double(i) / n));
  };
  Eigen::Vector2d cursor = wp[0];
  for (size_t i = 1; i + 1 < wp.size(); ++i) {
    const Eigen::Vector2d in = (wp[i] - wp[i - 1]), out = (wp[i + 1] - wp[i]);
    const double r = std::min({radius, 0.5 * in.norm(), 0.5 * out.norm()});
    const Eigen::Vector2d a = wp[i] - in.normalized() * r, b = wp[i] + out.normalized() * r;
    add_line(cursor, a);
    const int n = std::max(2, static_cast<int>(std::ceil(2.0 * r / step)));
    for (int k = 1; k <= n; ++k) {
      const double t = double(k) / n;
      curve.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * wp[i] + t * t * b);
    }
    cursor = b;
  }
  add_line(cursor, wp.back());
  p.xy_.push_back(curve[0]);
  p.s_.push_back(0);
  for (size_t i = 1; i < curve.size(); ++i) {
    const double d = (curve[i] - p.xy_.back()).norm();
    if (d < 1e-6) continue;
    p.xy_.push_back(curve[i]);
    p.s_.push_back(p.s_.back() + d);
  }
  return p;
}

void DensePath::Eval(double s, Eigen::Vector2d* xy, double* yaw) const {
  CAMLOC_CHECK(xy_.size() >= 2, "empty path");
  s = std::clamp(s, 0.0, length());
  size_t i = std::upper_bound(s_.begin(), s_.end(), s) - s_.begin();
  i = std::clamp<size_t>(i, 1, s_.size() - 1);
  const double t = (s - s_[i - 1]) / std::max(1e-12, s_[i] - s_[i - 1]);
  *xy = xy_[i - 1] + t * (xy_[i] - xy_[i - 1]);
  // Heading from a window of +-1 m, so that it turns smoothly.
  auto at = [&](double q) {
    q = std::clamp(q, 0.0, length());
    size_t j = std::upper_bound(s_.begin(), s_.end(), q) - s_.begin();
    j = std::clamp<size_t>(j, 1, s_.size() - 1);
    const double u = (q - s_[j - 1]) / std::max(1e-12, s_[j] - s_[j - 1]);
    return Eigen::Vector2d(xy_[j - 1] + u * (xy_[j] - xy_[j - 1]));
  };
  const Eigen::Vector2d d = at(s + 1.0) - at(s - 1.0);
  *yaw = std::atan2(d.y(), d.x());
}

DensePath DensePath::Offset(const std::vector<double>& off) const {
  CAMLOC_CHECK(off.size() == xy_.size(), "one offset per point");
  std::vector<Eigen::Vector2d> q(xy_.size());
  for (size_t i = 0; i < xy_.size(); ++i) {
    Eigen::Vector2d xy;
    double yaw;
    Eval(s_[i], &xy, &yaw);
    q[i] = xy_[i] + off[i] * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
  }
  DensePath p;
  p.xy_.push_back(q[0]);
  p.s_.push_back(0);
  for (size_t i = 1; i < q.size(); ++i) {
    const double d = (q[i] - p.xy_.back()).norm();
    if (d < 1e-6) continue;
    p.xy_.push_back(q[i]);
    p.s_.push_back(p.s_.back() + d);
  }
  return p;
}

std::vector<Eigen::Vector2d> SurveyWaypoints(const Garage& g) {
  std::vector<Eigen::Vector2d> w;
  const double xl = g.cross_x.front(), xr = g.cross_x.back();
  // Serpentine through the aisles ...
  for (size_t a = 0; a < g.aisle_y.size(); ++a) {
    const bool forward = a % 2 == 0;
    w.emplace_back(forward ? xl : xr, g.aisle_y[a]);
    w.emplace_back(forward ? xr : xl, g.aisle_y[a]);
  }
  // ... then back along every cross aisle in turn (connected through the end aisles).
  const double y0 = g.aisle_y.front(), y1 = g.aisle_y.back();
  bool at_top = true;
  double x_now = w.back().x();
  std::vector<double> cross = g.cross_x;
  if (std::abs(x_now - xr) < 1e-6) std::reverse(cross.begin(), cross.end());
  for (double cx : cross) {
    if (std::abs(cx - x_now) > 1e-6) w.emplace_back(cx, at_top ? y1 : y0);
    w.emplace_back(cx, at_top ? y0 : y1);
    at_top = !at_top;
    x_now = cx;
  }
  return w;
}

std::vector<Eigen::Vector2d> RandomWaypoints(const Garage& g, uint64_t seed, double min_length_m) {
  // Nodes (c, a): cross aisle c meets aisle a.
  const int nc = static_cast<int>(g.cross_x.size()), na = static_cast<int>(g.aisle_y.size());
  Rng rng(seed);
  int c = rng.UniformInt(0, nc - 1), a = rng.UniformInt(0, na - 1);
  int pc = -1, pa = -1;
  std::vector<Eigen::Vector2d> w;
  auto node = [&](int ci, int ai) { return Eigen::Vector2d(g.cross_x[ci], g.aisle_y[ai]); };
  // Start part-way along an aisle so that trajectories do not all begin at a node.
  {
    const int c2 = c + (c + 1 < nc ? 1 : -1);
    const double u = rng.Uniform(0.1, 0.6);
    w.push_back(node(c, a) + u * (node(c2, a) - node(c, a)));
    pc = c2;
    pa = a;
  }
  w.push_back(node(c, a));
  double length = (w[1] - w[0]).norm();
  while (length < min_length_m) {
    std::vector<std::pair<int, int>> next;
    if (c > 0) next.emplace_back(c - 1, a);
    if (c + 1 < nc) next.emplace_back(c + 1, a);
    if (a > 0) next.emplace_back(c, a - 1);
    if (a + 1 < na) next.emplace_back(c, a + 1);
    std::vector<std::pair<int, int>> allowed;
    for (const auto& n : next)
      if (!(n.first == pc && n.second == pa)) allowed.push_back(n);
    if (allowed.empty()) allowed = next;
    const auto pick = allowed[rng.UniformInt(0, static_cast<int>(allowed.size()) - 1)];
    pc = c;
    pa = a;
    c = pick.first;
    a = pick.second;
    length += (node(c, a) - w.back()).norm();
    w.push_back(node(c, a));
  }
  // Merge collinear points so corners are only where the route turns.
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : w) {
    if (out.size() >= 2) {
      const Eigen::Vector2d d0 = out.back() - out[out.size() - 2], d1 = p - out.back();
      if (std::abs(d0.x() * d1.y() - d0.y() * d1.x()) < 1e-9 && d0.dot(d1) > 0) {
        out.back() = p;
        continue;
      }
    }
    out.push_back(p);
  }
  return out;
}

Status TrajectoryOptions::Check() const {
  std::ostringstream e;
  if (!(min_spacing_m > 0 && max_spacing_m >= min_spacing_m))
    e << "keyframe spacing: expected 0 < min <= max, got [" << min_spacing_m << ", " << max_spacing_m << "] m";
  else if (!(speed_mps > 0))
    e << "speed: expected > 0 m/s, got " << speed_mps;
  else if (!(lateral_amplitude_m >= 0 && lateral_amplitude_m < 2.0))
    e << "lateral amplitude: expected in [0, 2) m, got " << lateral_amplitude_m;
  return e.str().empty() ? Status::Ok() : Status::Error("trajectory options: " + e.str());
}

Pose VehiclePose(const Eigen::Vector2d& xy, double yaw, double roll, double pitch) {
  return Pose::FromRollPitchYaw(roll, pitch, yaw, Eigen::Vector3d(xy.x(), xy.y(), 0.0));
}

Result<Trajectory> MakeVehicleTrajectory(const Garage& g, int trajectory, int time, int frames,
                                         const TrajectoryOptions& o) {
  CAMLOC_RETURN_IF_ERROR(o.Check());
  if (frames < 1) return Result<Trajectory>::Error("trajectory: expected at least 1 frame, got " + std::to_string(frames));
  const uint64_t route_seed = HashOf(g.seed, static_cast<uint64_t>(g.index), 0x1F83D9ABull + static_cast<uint64_t>(trajectory));
  // Keyframe spacings first: they fix the length the route needs.
  Rng srng(HashCombine(route_seed, 1));
  std::vector<double> spacing(frames, 0.0);
  double need = 0;
  for (int i = 1; i < frames; ++i) need += spacing[i] = srng.Uniform(o.min_spacing_m, o.max_spacing_m);
  const auto wp = RandomWaypoints(g, route_seed, 1.1 * need + 20.0);  // corners shorten it
  DensePath base = DensePath::FromWaypoints(wp, o.corner_radius_m);
  if (base.empty()) return Result<Trajectory>::Error("trajectory: the garage has no aisles to drive");
  // Slow weaving: the same for every time, plus a small per-time difference.
  Rng wrng(HashCombine(route_seed, 2));
  const double lam = wrng.Uniform(25, 50), ph = wrng.Uniform(0, 6.283185307179586);
  Rng trng(HashOf(route_seed, 3, static_cast<uint64_t>(time)));
  const double tlam = trng.Uniform(15, 30), tph = trng.Uniform(0, 6.283185307179586);
  const double tamp = time == 0 ? 0.0 : o.time_jitter_m;
  std::vector<double> off(base.points().size());
  for (size_t i = 0; i < off.size(); ++i) {
    const double s = base.arc_length()[i];
    const double ramp = std::min(1.0, s / 5.0);
    off[i] = ramp * (o.lateral_amplitude_m * std::sin(6.283185307179586 * s / lam + ph) +
                     tamp * std::sin(6.283185307179586 * s / tlam + tph));
  }
  const DensePath path = base.Offset(off);
  Trajectory traj;
  double s = 1.0;  // leave the first metre for the heading window
  Rng rp(HashOf(route_seed, 4, static_cast<uint64_t>(time)));
  for (int i = 0; i < frames; ++i) {
    s += spacing[i];
    Eigen::Vector2d xy;
    double yaw;
    path.Eval(s, &xy, &yaw);
    // Suspension: small roll and pitch (about 0.3 degrees).
    const double roll = DegToRad(0.3) * rp.Normal(), pitch = DegToRad(0.3) * rp.Normal();
    traj.Add(s / o.speed_mps, VehiclePose(xy, yaw, roll, pitch));
  }
  return traj;
}

}  // namespace camloc::sim
