#include "core/annotate/annotation_json.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/stat.h>

namespace camloc::annotate {
namespace {

using nlohmann::json;

const char* TypeName(const json& j) { return j.type_name(); }

// "line L, column C" of a byte offset into text (1-based).
std::string LineColumn(const std::string& text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1, col = 1;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

struct SchemaError {
  std::string message;
};

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw SchemaError{where + ": " + what};
}

int64_t FrameIndex(const json& j, const std::string& where) {
  if (!j.is_number_integer()) Fail(where, std::string("expected a non-negative integer, found ") + TypeName(j));
  const int64_t v = j.get<int64_t>();
  if (v < 0) Fail(where, "expected a non-negative integer, found " + std::to_string(v));
  return v;
}

json FrameToJson(const FrameAnnotation& a) {
  json f;
  f["frame"] = a.frame;
  f["tags"] = json::array();
  for (const auto& t : a.tags) f["tags"].push_back(t);
  f["severity"] = a.severity;
  f["note"] = a.note;
  f["bookmark"] = a.bookmark;
  return f;
}

json SetToJson(const AnnotationSet& set, const AnnotationFilter* filter) {
  json root;
  root["version"] = kAnnotationsVersion;
  root["tags"] = set.tags();
  json frames = json::array();
  for (const auto& [frame, a] : set.frames())
    if (!filter || Matches(a, *filter)) frames.push_back(FrameToJson(a));
  root["frames"] = std::move(frames);
  root["dismissed_suggestions"] = json::array();
  for (int64_t f : set.dismissed()) root["dismissed_suggestions"].push_back(f);
  return root;
}

AnnotationSet ParseRoot(const json& root, const std::string& source, LoadErrorKind* kind) {
  *kind = LoadErrorKind::kSchema;
  if (!root.is_object()) Fail(source, std::string("expected a JSON object at the top, found ") + TypeName(root));
  if (!root.contains("version"))
    Fail(source, "missing key \"version\" (an integer; this camloc writes " +
                     std::to_string(kAnnotationsVersion) + ")");
  const json& v = root["version"];
  if (!v.is_number_integer())
    Fail(source + ": /version", std::string("expected an integer, found ") + TypeName(v));
  const int64_t version = v.get<int64_t>();
  if (version > kAnnotationsVersion) {
    *kind = LoadErrorKind::kNewerVersion;
    Fail(source, "version " + std::to_string(version) +
                     " is newer than this camloc reads (up to " + std::to_string(kAnnotationsVersion) +
                     "); the file was left untouched");
  }
  if (version < 1) Fail(source + ": /version", "expected 1 or more, found " + std::to_string(version));

  AnnotationSet set;
  if (root.contains("tags")) {
    const json& tags = root["tags"];
    if (!tags.is_array()) Fail(source + ": /tags", std::string("expected an array of strings, found ") + TypeName(tags));
    std::vector<std::string> vocab;
    for (size_t i = 0; i < tags.size(); ++i) {
      if (!tags[i].is_string())
        Fail(source + ": /tags/" + std::to_string(i), std::string("expected a string, found ") + TypeName(tags[i]));
      vocab.push_back(tags[i].get<std::string>());
    }
    set.SetVocabulary(std::move(vocab));
  }
  if (!root.contains("frames")) Fail(source, "missing key \"frames\" (an array)");
  const json& frames = root["frames"];
  if (!frames.is_array()) Fail(source + ": /frames", std::string("expected an array, found ") + TypeName(frames));
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string where = source + ": /frames/" + std::to_string(i);
    const json& f = frames[i];
    if (!f.is_object()) Fail(where, std::string("expected an object, found ") + TypeName(f));
    if (!f.contains("frame")) Fail(where, "missing key \"frame\" (the frame index)");
    FrameAnnotation a;
    a.frame = FrameIndex(f["frame"], where + "/frame");
    if (set.Find(a.frame)) Fail(where + "/frame", "frame " + std::to_string(a.frame) + " appears twice");
    if (f.contains("tags")) {
      const json& t = f["tags"];
      if (!t.is_array()) Fail(where + "/tags", std::string("expected an array of strings, found ") + TypeName(t));
      for (size_t k = 0; k < t.size(); ++k) {
        if (!t[k].is_string() || t[k].get<std::string>().empty())
          Fail(where + "/tags/" + std::to_string(k),
               std::string("expected a non-empty string, found ") + (t[k].is_string() ? "\"\"" : TypeName(t[k])));
        a.tags.insert(t[k].get<std::string>());
      }
    }
    if (f.contains("severity")) {
      const json& s = f["severity"];
      std::optional<int> sev;
      if (s.is_number_integer()) {
        const int64_t x = s.get<int64_t>();
        if (x >= kSeverityNone && x <= kSeverityMax) sev = static_cast<int>(x);
      } else if (s.is_string()) {
        sev = ParseSeverity(s.get<std::string>());
      }
      if (!sev) Fail(where + "/severity", "expected 0..3 or \"none\", \"low\", \"medium\", \"high\", found " + s.dump());
      a.severity = *sev;
    }
    if (f.contains("note")) {
      const json& n = f["note"];
      if (!n.is_string()) Fail(where + "/note", std::string("expected a string, found ") + TypeName(n));
      a.note = n.get<std::string>();
    }
    if (f.contains("bookmark")) {
      const json& b = f["bookmark"];
      if (!b.is_boolean()) Fail(where + "/bookmark", std::string("expected true or false, found ") + TypeName(b));
      a.bookmark = b.get<bool>();
    }
    set.Put(a);
  }
  if (root.contains("dismissed_suggestions")) {
    const json& d = root["dismissed_suggestions"];
    if (!d.is_array())
      Fail(source + ": /dismissed_suggestions", std::string("expected an array of frame indices, found ") + TypeName(d));
    for (size_t i = 0; i < d.size(); ++i)
      set.SetDismissed(FrameIndex(d[i], source + ": /dismissed_suggestions/" + std::to_string(i)), true);
  }
  *kind = LoadErrorKind::kNone;
  return set;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string AnnotationsToJson(const AnnotationSet& set) { return SetToJson(set, nullptr).dump(2) + "\n"; }

std::string AnnotationsToJson(const AnnotationSet& set, const AnnotationFilter& filter) {
  return SetToJson(set, &filter).dump(2) + "\n";
}

Result<AnnotationSet> AnnotationsFromJson(const std::string& text, const std::string& source,
                                          LoadErrorKind* kind) {
  LoadErrorKind k = LoadErrorKind::kMalformed;
  if (!kind) kind = &k;
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    *kind = LoadErrorKind::kMalformed;
    // e.byte is 1-based: the byte at which parsing stopped.
    const size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    const size_t p = what.find("parse error");
    if (p != std::string::npos) what = what.substr(p);
    return Result<AnnotationSet>::Error(source + ": not valid JSON at byte " + std::to_string(offset) +
                                        " (" + LineColumn(text, offset) + "): " + what);
  } catch (const json::exception& e) {  // e.g. a number out of range
    *kind = LoadErrorKind::kMalformed;
    return Result<AnnotationSet>::Error(source + ": not valid JSON: " + e.what());
  }
  try {
    return ParseRoot(root, source, kind);
  } catch (const SchemaError& e) {
    return Result<AnnotationSet>::Error(e.message);
  } catch (const json::exception& e) {  // e.g. invalid UTF-8 in a string
    *kind = LoadErrorKind::kSchema;
    return Result<AnnotationSet>::Error(source + ": " + e.what());
  }
}

Result<AnnotationSet> ReadAnnotationsFile(const std::string& path, LoadErrorKind* kind) {
  LoadErrorKind k;
  if (!kind) kind = &k;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 && errno == ENOENT) {
    *kind = LoadErrorKind::kMissing;
    return Result<AnnotationSet>::Error(path + ": no such file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  if (in) buf << in.rdbuf();
  if (!in || in.bad()) {
    *kind = LoadErrorKind::kUnreadable;
    return Result<AnnotationSet>::Error(path + ": cannot read (" + std::strerror(errno) + ")");
  }
  return AnnotationsFromJson(buf.str(), path, kind);
}

std::string AnnotationsToCsv(const AnnotationSet& set, const AnnotationFilter& filter) {
  std::string out = "frame,severity,bookmark,tags,note\n";
  for (const auto& a : set.Filtered(filter)) {
    std::string tags;
    for (const auto& t : a.tags) tags += (tags.empty() ? "" : ";") + t;
    out += std::to_string(a.frame) + "," + SeverityName(a.severity) + "," + (a.bookmark ? "1" : "0") + "," +
           CsvField(tags) + "," + CsvField(a.note) + "\n";
  }
  return out;
}

}  // namespace camloc::annotate
