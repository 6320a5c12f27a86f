// A reader for the small part of YAML that camera calibration files use (not part of the
// public API of core/io).
//
// camloc used to hand calib.yaml to OpenCV's cv::FileStorage, whose YAML parser loops
// forever on some malformed text (fuzzing found three such inputs, kept in
// tests/data/fuzz/calib_yaml/). This reader is a plain recursive descent over lines with a
// nesting limit: every call either consumes input or fails, so it always ends.
//
// What it reads (what OpenCV's FileStorage and ROS camera_info files write):
//   * `%YAML:1.0` / `%YAML 1.2` directives, one `---` before and `...` after the document;
//   * `# comments` (at a line start or after a blank, outside quotes);
//   * block maps (`key: value`, nested by indentation, keys plain or quoted), block
//     sequences (`- item`, also `- key: value`), flow sequences and maps (`[1, 2]`,
//     `{a: 1}`), which may span lines and nest;
//   * scalars: plain, 'single' (with '' for a quote) and "double" quoted (\\ \" \n \t \/);
//   * a `!!tag` before a value (OpenCV's `!!opencv-matrix`), kept in YamlNode::tag.
// What it refuses, with the file and line: tabs in indentation, anchors and aliases (&a *a),
// block scalars (| >), quoted strings spanning lines, duplicate keys, text after a closed
// list, anything nested more than 64 deep, files over 16 MiB.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/base/status.h"

namespace camloc::io::internal {

struct YamlNode {
  enum class Kind { kNull, kScalar, kSeq, kMap };
  Kind kind = Kind::kNull;
  int line = 0;              // 1-based line where the node starts
  std::string tag;           // "!!opencv-matrix", or empty
  std::string scalar;        // kScalar: the text, quotes removed and escapes resolved
  bool quoted = false;       // kScalar written in quotes (never a number then)
  std::vector<YamlNode> items;                           // kSeq
  std::vector<std::pair<std::string, YamlNode>> fields;  // kMap, in file order

  bool IsNull() const { return kind == Kind::kNull; }
  bool IsScalar() const { return kind == Kind::kScalar; }
  bool IsSeq() const { return kind == Kind::kSeq; }
  bool IsMap() const { return kind == Kind::kMap; }
  // The value of `key` in a map, or nullptr (also for non-maps).
  const YamlNode* Find(const std::string& key) const;
  // An unquoted scalar that is entirely a decimal number (1, -2.5e+03, .5, 0.); YAML's
  // .inf/.nan count too, so that callers can say "not finite". Sets *value.
  bool AsNumber(double* value) const;
};

// Parses `text` (read from `path`, which error messages name with the line number).
// An empty document gives a null node.
Result<YamlNode> ParseYaml(const std::string& path, const std::string& text);

}  // namespace camloc::io::internal
