#include "core/base/json_int.h"
#include "core/localize/trace_io.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace camloc::localize {

namespace {
using nlohmann::json;

json Number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json PoseJson(const Pose& p) {
  const auto& q = p.rotation();
  const auto& t = p.translation();
  return json{{"t", {t.x(), t.y(), t.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

json IterationJson(const IterationTrace& it, bool with_candidates) {
  json j{{"pose_before", PoseJson(it.pose_before)}, {"pose_after", PoseJson(it.pose_after)},
         {"chosen", it.chosen}, {"value", Number(it.value)}, {"step_trans_m", it.step_trans_m},
         {"step_rot_deg", it.step_rot_deg}, {"spread_trans_m", it.spread_trans_m},
         {"spread_rot_deg", it.spread_rot_deg}, {"render_ms", it.render_ms},
         {"predict_ms", it.predict_ms}, {"total_ms", it.total_ms}, {"stage", it.stage}};
  json c = json::array();
  if (with_candidates)
    for (const auto& cand : it.candidates)
      c.push_back({{"pose", PoseJson(cand.world_from_camera)}, {"value", Number(cand.value)},
                   {"delta", PoseJson(cand.delta)}, {"corrected", PoseJson(cand.corrected)}});
  j["candidates"] = std::move(c);
  return j;
}

// Reading: each helper throws std::runtime_error naming the JSON path.
struct Reader {
  std::string path;
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const {
    throw std::runtime_error(path + ": " + where + ": " + what);
  }
  const json& Get(const json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where, "missing field '" + key + "'");
    return j.at(key);
  }
  template <typename T>
  T Int(const json& j, const std::string& key, const std::string& where) const {
    const double d = Num(j, key, where);
    const auto v = WholeNumberAs<T>(d);
    if (!v) Fail(where + "." + key, "expected a whole number in range, got " + std::to_string(d));
    return *v;
  }
  double Num(const json& j, const std::string& key, const std::string& where, bool nullable = false) const {
    const json& v = Get(j, key, where);
    if (nullable && v.is_null()) return kNoValue;
    if (!v.is_number()) Fail(where + "." + key, "expected a number");
    return v.get<double>();
  }
  Pose PoseOf(const json& j, const std::string& key, const std::string& where) const {
    const json& p = Get(j, key, where);
    const std::string w = where + "." + key;
    const json& t = Get(p, "t", w);
    const json& q = Get(p, "q", w);
    if (!t.is_array() || t.size() != 3) Fail(w + ".t", "expected 3 numbers");
    if (!q.is_array() || q.size() != 4) Fail(w + ".q", "expected 4 numbers (qx qy qz qw)");
    for (const auto& v : t) if (!v.is_number()) Fail(w + ".t", "expected numbers");
    for (const auto& v : q) if (!v.is_number()) Fail(w + ".q", "expected numbers");
    Eigen::Quaterniond quat(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
    // stableNorm: a plain norm overflows (1e200 components) or underflows (1e-170) and a
    // rotation read here would then be written back as a zero quaternion.
    const double n = quat.coeffs().stableNorm();
    if (!(n > 0)) Fail(w + ".q", "zero quaternion");
    if (!std::isfinite(n)) Fail(w + ".q", "quaternion norm is not finite");
    quat.coeffs() /= n;
    return Pose(quat, Eigen::Vector3d(t[0].get<double>(), t[1].get<double>(), t[2].get<double>()));
  }
};
}  // namespace

std::string TraceToJson(const std::vector<FrameTrace>& frames, bool with_candidates) {
  json out{{"format", "camloc-localize-trace"}, {"version", 1}};
  json fr = json::array();
  for (const auto& f : frames) {
    const auto& r = f.result;
    json its = json::array();
    for (const auto& it : r.iterations) its.push_back(IterationJson(it, with_candidates));
    fr.push_back({{"frame", f.frame}, {"stamp", f.stamp_s}, {"method", r.method},
                  {"stop_reason", ToString(r.stop_reason)}, {"initial", PoseJson(r.initial)},
                  {"estimate", PoseJson(r.world_from_camera)}, {"value", Number(r.value)},
                  {"evaluations", r.evaluations}, {"total_ms", r.total_ms}, {"iterations", std::move(its)}});
    if (r.agreeing_starts > 0) {  // a multi-start run's agreement
      fr.back()["agreeing_starts"] = r.agreeing_starts;
      fr.back()["start_spread_m"] = Number(r.start_spread_m);
    }
  }
  out["frames"] = std::move(fr);
  return out.dump();
}

Status WriteTraceJson(const std::string& path, const std::vector<FrameTrace>& frames, bool with_candidates) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Status::Error("cannot open '" + tmp + "' for writing");
    f << TraceToJson(frames, with_candidates) << "\n";
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      return Status::Error("cannot write '" + tmp + "' (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Status::Error("cannot rename '" + tmp + "' to '" + path + "'");
  }
  return Status::Ok();
}

Result<std::vector<FrameTrace>> ReadTraceJson(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Result<std::vector<FrameTrace>>::Error("cannot open trace file '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    return Result<std::vector<FrameTrace>>::Error(path + ": not valid JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. a number out of range
    return Result<std::vector<FrameTrace>>::Error(path + ": not valid JSON: " + e.what());
  }
  const Reader rd{path};
  std::vector<FrameTrace> frames;
  try {
    if (!j.is_object() || j.value("format", "") != "camloc-localize-trace")
      rd.Fail("$", "not a camloc localization trace (field 'format' is not 'camloc-localize-trace')");
    if (rd.Num(j, "version", "$") != 1) rd.Fail("$.version", "unsupported version (expected 1)");
    const json& arr = rd.Get(j, "frames", "$");
    if (!arr.is_array()) rd.Fail("$.frames", "expected an array");
    for (size_t i = 0; i < arr.size(); ++i) {
      const json& fj = arr[i];
      const std::string w = "$.frames[" + std::to_string(i) + "]";
      FrameTrace ft;
      ft.frame = rd.Int<int64_t>(fj, "frame", w);
      ft.stamp_s = rd.Num(fj, "stamp", w);
      auto& r = ft.result;
      const json& m = rd.Get(fj, "method", w);
      if (!m.is_string()) rd.Fail(w + ".method", "expected a string");
      r.method = m.get<std::string>();
      const json& sr = rd.Get(fj, "stop_reason", w);
      if (!sr.is_string()) rd.Fail(w + ".stop_reason", "expected a string");
      auto reason = ParseStopReason(sr.get<std::string>());
      if (!reason.ok()) rd.Fail(w + ".stop_reason", reason.message());
      r.stop_reason = *reason;
      r.initial = rd.PoseOf(fj, "initial", w);
      r.world_from_camera = rd.PoseOf(fj, "estimate", w);
      r.value = rd.Num(fj, "value", w, true);
      r.evaluations = rd.Int<int>(fj, "evaluations", w);
      r.total_ms = rd.Num(fj, "total_ms", w);
      if (fj.contains("agreeing_starts")) {  // multi-start runs only
        r.agreeing_starts = rd.Int<int>(fj, "agreeing_starts", w);
        if (r.agreeing_starts < 1) rd.Fail(w + ".agreeing_starts", "must be >= 1");
        r.start_spread_m = rd.Num(fj, "start_spread_m", w, true);
      }
      const json& its = rd.Get(fj, "iterations", w);
      if (!its.is_array()) rd.Fail(w + ".iterations", "expected an array");
      for (size_t k = 0; k < its.size(); ++k) {
        const json& ij = its[k];
        const std::string wi = w + ".iterations[" + std::to_string(k) + "]";
        IterationTrace it;
        it.pose_before = rd.PoseOf(ij, "pose_before", wi);
        it.pose_after = rd.PoseOf(ij, "pose_after", wi);
        it.chosen = rd.Int<int>(ij, "chosen", wi);
        it.value = rd.Num(ij, "value", wi, true);
        it.step_trans_m = rd.Num(ij, "step_trans_m", wi);
        it.step_rot_deg = rd.Num(ij, "step_rot_deg", wi);
        it.spread_trans_m = rd.Num(ij, "spread_trans_m", wi);
        it.spread_rot_deg = rd.Num(ij, "spread_rot_deg", wi);
        it.render_ms = rd.Num(ij, "render_ms", wi);
        it.predict_ms = rd.Num(ij, "predict_ms", wi);
        it.total_ms = rd.Num(ij, "total_ms", wi);
        if (ij.contains("stage")) {  // traces written before chained localizers have none
          it.stage = rd.Int<int>(ij, "stage", wi);
          if (it.stage < 0) rd.Fail(wi + ".stage", "must be >= 0");
        }
        const json& cs = rd.Get(ij, "candidates", wi);
        if (!cs.is_array()) rd.Fail(wi + ".candidates", "expected an array");
        for (size_t c = 0; c < cs.size(); ++c) {
          const std::string wc = wi + ".candidates[" + std::to_string(c) + "]";
          CandidateTrace ct;
          ct.world_from_camera = rd.PoseOf(cs[c], "pose", wc);
          ct.value = rd.Num(cs[c], "value", wc, true);
          ct.delta = rd.PoseOf(cs[c], "delta", wc);
          ct.corrected = rd.PoseOf(cs[c], "corrected", wc);
          it.candidates.push_back(ct);
        }
        if (!it.candidates.empty() && (it.chosen < 0 || it.chosen >= static_cast<int>(it.candidates.size())))
          rd.Fail(wi + ".chosen", "index out of range of the candidates");
        r.iterations.push_back(std::move(it));
      }
      frames.push_back(std::move(ft));
    }
  } catch (const std::runtime_error& e) {
    return Result<std::vector<FrameTrace>>::Error(e.what());
  } catch (const json::exception& e) {  // a field of an unexpected type, e.g. "format": [ ... ]
    return Result<std::vector<FrameTrace>>::Error(path + ": " + e.what());
  }
  return frames;
}

}  // namespace camloc::localize
