#include "core/io/yaml_reader.h"

#include <cctype>
#include <limits>
#include <set>

#include "core/io/io_util.h"

namespace camloc::io::internal {

const YamlNode* YamlNode::Find(const std::string& key) const {
  for (const auto& [k, v] : fields)
    if (k == key) return &v;
  return nullptr;
}

bool YamlNode::AsNumber(double* value) const {
  if (kind != Kind::kScalar || quoted || scalar.empty()) return false;
  const std::string& s = scalar;
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".inf" || lower == "+.inf" || lower == "-.inf" || lower == ".nan") {
    *value = lower == ".nan" ? std::numeric_limits<double>::quiet_NaN()
             : lower[0] == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
    return true;
  }
  // Decimal only: from_chars would also take "inf", "nan" and hexadecimal-looking text.
  bool digit = false;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c))) digit = true;
    else if (c != '+' && c != '-' && c != '.' && c != 'e' && c != 'E') return false;
  }
  return digit && ParseDouble(s, value);
}

namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxBytes = 16u << 20;

struct Line {
  int number = 0;     // 1-based
  int indent = 0;     // leading blanks
  std::string text;   // without indentation, comment and trailing blanks
};

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

// Whether a quote at s[i] opens a quoted scalar (rather than being an apostrophe in a plain
// one, as in "bob's rig").
bool OpensQuote(const std::string& s, size_t i) {
  if (s[i] != '"' && s[i] != '\'') return false;
  if (i == 0) return true;
  const char p = s[i - 1];
  return IsBlank(p) || p == ':' || p == '[' || p == '{' || p == ',' || p == '-';
}

class Parser {
 public:
  explicit Parser(const std::string& path) : path_(path) {}

  Result<YamlNode> Run(const std::string& text) {
    if (text.size() > kMaxBytes)
      return Result<YamlNode>::Error(path_ + ": " + std::to_string(text.size()) +
                                     " bytes, more than a calibration file has (16 MiB at most)");
    if (!Split(text)) return Fail();
    YamlNode root;
    if (i_ < lines_.size()) {
      root.line = lines_[i_].number;
      size_t colon = 0;
      if (!FindKeyColon(lines_[i_].text, &colon)) {
        Error(lines_[i_].number, "expected 'key: value' (a calibration file is a map of keys), got " +
                                     Quote(lines_[i_].text));
        return Fail();
      }
      if (!ParseBlock(lines_[i_].indent, 0, &root)) return Fail();
      if (i_ < lines_.size()) {
        const Line& l = lines_[i_];
        Error(l.number, l.indent < lines_[0].indent
                            ? "indented less than the first line of the document"
                            : "expected 'key: value' at the indentation of the lines above, got " +
                                  Quote(l.text));
        return Fail();
      }
    }
    return root;
  }

 private:
  Result<YamlNode> Fail() const { return Result<YamlNode>::Error(error_); }

  bool Error(int line, const std::string& what) {
    if (error_.empty()) error_ = path_ + ":" + std::to_string(line) + ": " + what;
    return false;
  }

  // Cuts the text into content lines: drops blank and comment lines, directives, the
  // document markers, indentation and comments.
  bool Split(const std::string& text) {
    LineReader reader(text);
    std::string_view raw;
    bool started = false;  // a '---' or content seen
    while (reader.Next(&raw)) {
      const int no = reader.line_number();
      std::string s(raw);
      for (char c : s)
        if (c == '\0') return Error(no, "a NUL byte; not a text file");
      size_t ind = 0;
      while (ind < s.size() && s[ind] == ' ') ++ind;
      if (ind < s.size() && s[ind] == '\t') {
        // Tabs may follow content, never indent it.
        size_t j = ind;
        while (j < s.size() && IsBlank(s[j])) ++j;
        if (j < s.size() && s[j] != '#') return Error(no, "a tab in the indentation (YAML indents with blanks)");
      }
      // Comment: '#' at the start or after a blank, outside quotes.
      char quote = 0;
      for (size_t i = ind; i < s.size(); ++i) {
        const char c = s[i];
        if (quote) {
          if (c == '\\' && quote == '"' && i + 1 < s.size()) ++i;
          else if (c == quote) quote = 0;
        } else if (OpensQuote(s, i)) {
          quote = c;
        } else if (c == '#' && (i == ind || IsBlank(s[i - 1]))) {
          s.resize(i);
          break;
        }
      }
      while (!s.empty() && IsBlank(s.back())) s.pop_back();
      if (s.size() <= ind) continue;
      std::string t = s.substr(ind);
      if (t[0] == '%' && ind == 0) {
        if (started) return Error(no, "a directive (" + Quote(t) + ") after the document started");
        continue;
      }
      if (ind == 0 && (t == "---" || t.rfind("--- ", 0) == 0)) {
        if (started) return Error(no, "a second document ('---'); a calibration file holds one");
        started = true;
        t = std::string(Trim(t.substr(3)));
        if (t.empty()) continue;
        ind = 4;  // "--- value": the value follows on the marker's line
      }
      if (ind == 0 && (t == "..." || t.rfind("... ", 0) == 0)) break;  // end of the document
      started = true;
      lines_.push_back(Line{no, static_cast<int>(ind), t});
    }
    return true;
  }

  // ---- block structure ----

  // The node whose first line is lines_[i_], indented `indent`.
  bool ParseBlock(int indent, int depth, YamlNode* out) {
    if (depth > kMaxDepth) return Error(lines_[i_].number, "nested more than 64 deep");
    const Line& l = lines_[i_];
    out->line = l.number;
    if (l.text == "-" || l.text.rfind("- ", 0) == 0) return ParseBlockSeq(indent, depth, out);
    size_t colon = 0;
    if (FindKeyColon(l.text, &colon)) return ParseBlockMap(indent, depth, out);
    // A value on a line of its own (after "key:"), e.g. a flow list or a scalar.
    size_t col = 0;
    if (!ParseInlineValue(depth, &col, out)) return false;
    return true;
  }

  bool ParseBlockSeq(int indent, int depth, YamlNode* out) {
    out->kind = YamlNode::Kind::kSeq;
    while (i_ < lines_.size() && lines_[i_].indent == indent &&
           (lines_[i_].text == "-" || lines_[i_].text.rfind("- ", 0) == 0)) {
      Line& l = lines_[i_];
      YamlNode item;
      item.line = l.number;
      size_t skip = 1;
      while (skip < l.text.size() && IsBlank(l.text[skip])) ++skip;
      if (skip >= l.text.size()) {  // "-" alone: the item is the indented block below
        ++i_;
        if (!ParseNested(indent, depth, l.number, &item)) return false;
      } else {
        // "- rest": rest is parsed as if it were a line of its own, indented past the dash.
        l.text = l.text.substr(skip);
        l.indent += static_cast<int>(skip);
        if (!ParseBlock(l.indent, depth + 1, &item)) return false;
      }
      out->items.push_back(std::move(item));
    }
    return CheckNotDeeper(indent, "");
  }

  bool ParseBlockMap(int indent, int depth, YamlNode* out) {
    out->kind = YamlNode::Kind::kMap;
    std::set<std::string> seen;
    while (i_ < lines_.size() && lines_[i_].indent == indent) {
      const Line& l = lines_[i_];
      const int no = l.number;
      size_t colon = 0;
      if (!FindKeyColon(l.text, &colon)) {
        if (l.text == "-" || l.text.rfind("- ", 0) == 0)
          return Error(no, "a '- item' among the 'key: value' lines of a map");
        return Error(no, "expected 'key: value', got " + Quote(l.text));
      }
      std::string key;
      if (!ParseKey(no, l.text.substr(0, colon), &key)) return false;
      if (!seen.insert(key).second) return Error(no, "key '" + key + "' appears twice");
      YamlNode value;
      value.line = no;
      size_t col = colon + 1;
      while (col < l.text.size() && IsBlank(l.text[col])) ++col;
      if (!ParseValueAfter(indent, depth, col, &value)) return false;
      out->fields.emplace_back(std::move(key), std::move(value));
    }
    return CheckNotDeeper(indent, "");
  }

  // After a map's "key:" or a tag: the rest of the line from `col`, or the block below.
  bool ParseValueAfter(int indent, int depth, size_t col, YamlNode* value) {
    const Line& l = lines_[i_];
    const int no = l.number;
    if (col < l.text.size() && l.text[col] == '!') {
      size_t end = col;
      while (end < l.text.size() && !IsBlank(l.text[end])) ++end;
      value->tag = l.text.substr(col, end - col);
      if (value->tag.rfind("!!", 0) != 0 || value->tag.size() == 2)
        return Error(no, "unsupported tag " + Quote(value->tag) + " (only !!name tags are read)");
      col = end;
      while (col < l.text.size() && IsBlank(l.text[col])) ++col;
    }
    if (col >= l.text.size()) {  // the value is the indented block below (or null)
      ++i_;
      // A block sequence may sit at its key's indentation ("key:\n- a\n- b").
      if (i_ < lines_.size() && lines_[i_].indent == indent &&
          (lines_[i_].text == "-" || lines_[i_].text.rfind("- ", 0) == 0)) {
        std::string tag = value->tag;
        if (!ParseBlockSeq(indent, depth + 1, value)) return false;
        value->tag = tag;
      } else if (!ParseNested(indent, depth, no, value)) {
        return false;
      }
      value->line = no;  // a value below its key is reported at the key's line
      return true;
    }
    return ParseInlineValue(depth, &col, value);
  }

  // The block indented deeper than `indent` below line `no`, or null when there is none.
  bool ParseNested(int indent, int depth, int no, YamlNode* value) {
    if (i_ < lines_.size() && lines_[i_].indent > indent) {
      const std::string tag = value->tag;
      if (!ParseBlock(lines_[i_].indent, depth + 1, value)) return false;
      if (value->tag.empty()) value->tag = tag;
      return true;
    }
    value->kind = YamlNode::Kind::kNull;
    value->line = no;
    return true;
  }

  // A value that starts on lines_[i_] at column *col and ends on its line (a scalar) or on a
  // later one (a flow collection). Moves i_ past it.
  bool ParseInlineValue(int depth, size_t* col, YamlNode* value) {
    const Line& l = lines_[i_];
    const int no = l.number;
    const char c = l.text[*col];
    const int start_indent = l.indent;
    if (c == '[' || c == '{') {
      size_t li = i_, ci = *col;
      std::string tag = value->tag;
      if (!ParseFlow(&li, &ci, depth + 1, value)) return false;
      value->tag = tag;
      SkipBlanks(li, &ci);
      if (ci < lines_[li].text.size())
        return Error(lines_[li].number, "unexpected text after the list: " + Quote(lines_[li].text.substr(ci)));
      i_ = li + 1;
      return CheckNotDeeper(start_indent, " (a value continued on a new line?)");
    }
    if (c == '&' || c == '*') return Error(no, "anchors and aliases (& *) are not supported");
    if (c == '|' || c == '>') return Error(no, "block scalars (| >) are not supported");
    if (c == '@' || c == '`' || c == '%') return Error(no, "a value may not start with " + Quote(std::string(1, c)));
    if (c == '"' || c == '\'') {
      size_t ci = *col;
      if (!ParseQuoted(l, &ci, value)) return false;
      SkipBlanks(i_, &ci);
      if (ci < l.text.size())
        return Error(no, "unexpected text after the quoted string: " + Quote(l.text.substr(ci)));
    } else {
      const std::string s = l.text.substr(*col);
      int open = 0;  // brackets may appear in plain text ("rig[2]"), balanced
      for (char d : s) {
        if (d == '[' || d == '{') ++open;
        else if ((d == ']' || d == '}') && --open < 0)
          return Error(no, "'" + std::string(1, d) + "' closes nothing");
      }
      size_t colon = 0;
      if (FindKeyColon(s, &colon))
        return Error(no, "a 'key: value' inside a value (" + Quote(s) + "); nested maps go on lines of their own");
      value->kind = YamlNode::Kind::kScalar;
      value->scalar = s;
      value->line = no;
    }
    ++i_;
    return CheckNotDeeper(start_indent, " (a value continued on a new line?)");
  }

  // After a value or a block that started at `indent`: the next line must not be indented
  // deeper (a value continued on a new line is not read; a block ends at a shallower line).
  bool CheckNotDeeper(int indent, const char* what) {
    if (i_ < lines_.size() && lines_[i_].indent > indent)
      return Error(lines_[i_].number, std::string("unexpected indentation") + what + ": " + Quote(lines_[i_].text));
    return true;
  }

  // Where the ':' of "key: value" / "key:" is in `s` (outside quotes and brackets).
  static bool FindKeyColon(const std::string& s, size_t* colon) {
    if (s.empty() || s[0] == '[' || s[0] == '{' || (s[0] == '-' && (s.size() == 1 || IsBlank(s[1]))))
      return false;
    size_t i = 0;
    if (s[0] == '"' || s[0] == '\'') {  // quoted key
      const char q = s[0];
      for (i = 1; i < s.size(); ++i) {
        if (q == '"' && s[i] == '\\') ++i;
        else if (s[i] == q) {
          if (q == '\'' && i + 1 < s.size() && s[i + 1] == '\'') ++i;
          else break;
        }
      }
      if (i >= s.size()) return false;
      ++i;
      while (i < s.size() && IsBlank(s[i])) ++i;
      if (i < s.size() && s[i] == ':' && (i + 1 == s.size() || IsBlank(s[i + 1]))) {
        *colon = i;
        return true;
      }
      return false;
    }
    for (i = 0; i < s.size(); ++i) {
      const char c = s[i];
      if (c == ':' && (i + 1 == s.size() || IsBlank(s[i + 1]))) {
        *colon = i;
        return true;
      }
      if (c == '[' || c == '{' || c == ']' || c == '}' || c == ',') return false;
    }
    return false;
  }

  bool ParseKey(int no, const std::string& raw, std::string* key) {
    std::string k(Trim(raw));
    if (k.empty()) return Error(no, "a key is empty");
    if (k[0] == '"' || k[0] == '\'') {
      Line tmp{no, 0, k};
      size_t ci = 0;
      YamlNode n;
      if (!ParseQuoted(tmp, &ci, &n)) return false;
      *key = n.scalar;
      return true;
    }
    if (k[0] == '?' || k[0] == '&' || k[0] == '*' || k[0] == '!' || k[0] == '|' || k[0] == '>' || k[0] == '@' ||
        k[0] == '`' || k[0] == '%')
      return Error(no, "a key may not start with " + Quote(std::string(1, k[0])) + ": " + Quote(k));
    *key = k;
    return true;
  }

  // ---- scalars and flow collections ----

  void SkipBlanks(size_t li, size_t* ci) const {
    while (*ci < lines_[li].text.size() && IsBlank(lines_[li].text[*ci])) ++*ci;
  }

  // Skips blanks and line ends inside a flow collection. False at the end of the file.
  bool SkipFlowSpace(size_t* li, size_t* ci) const {
    while (*li < lines_.size()) {
      SkipBlanks(*li, ci);
      if (*ci < lines_[*li].text.size()) return true;
      ++*li;
      *ci = 0;
    }
    return false;
  }

  bool ParseQuoted(const Line& l, size_t* ci, YamlNode* out) {
    const std::string& s = l.text;
    const char q = s[*ci];
    std::string v;
    size_t i = *ci + 1;
    for (;; ++i) {
      if (i >= s.size()) return Error(l.number, "unterminated quoted string (quoted strings end on their line)");
      const char c = s[i];
      if (c == q) {
        if (q == '\'' && i + 1 < s.size() && s[i + 1] == '\'') {
          v += '\'';
          ++i;
          continue;
        }
        break;
      }
      if (q == '"' && c == '\\') {
        if (++i >= s.size()) return Error(l.number, "unterminated quoted string");
        switch (s[i]) {
          case '\\': v += '\\'; break;
          case '"': v += '"'; break;
          case '/': v += '/'; break;
          case 'n': v += '\n'; break;
          case 't': v += '\t'; break;
          case ' ': v += ' '; break;
          default:
            return Error(l.number, "unsupported escape " + Quote(std::string("\\") + s[i]) + " in a quoted string");
        }
        continue;
      }
      v += c;
    }
    out->kind = YamlNode::Kind::kScalar;
    out->quoted = true;
    out->scalar = std::move(v);
    out->line = l.number;
    *ci = i + 1;
    return true;
  }

  // A flow node at lines_[*li] column *ci (which is not blank).
  bool ParseFlow(size_t* li, size_t* ci, int depth, YamlNode* out) {
    if (depth > kMaxDepth) return Error(lines_[*li].number, "lists nested more than 64 deep");
    const Line& l = lines_[*li];
    out->line = l.number;
    const char c = l.text[*ci];
    if (c == '[' || c == '{') {
      const bool seq = c == '[';
      const char close = seq ? ']' : '}';
      const int open_line = l.number;
      out->kind = seq ? YamlNode::Kind::kSeq : YamlNode::Kind::kMap;
      std::set<std::string> seen;
      ++*ci;
      for (;;) {
        if (!SkipFlowSpace(li, ci)) return Error(open_line, std::string("a '") + c + "' is never closed");
        const Line& cur = lines_[*li];
        if (cur.text[*ci] == close) {
          ++*ci;
          return true;
        }
        if (cur.text[*ci] == ',') return Error(cur.number, "an empty entry (',' without a value)");
        if (seq) {
          YamlNode item;
          if (!ParseFlow(li, ci, depth + 1, &item)) return false;
          out->items.push_back(std::move(item));
        } else {
          YamlNode k;
          if (!ParseFlowScalar(li, ci, /*key=*/true, &k)) return false;
          if (!SkipFlowSpace(li, ci)) return Error(open_line, "a '{' is never closed");
          if (lines_[*li].text[*ci] != ':')
            return Error(lines_[*li].number, "expected ':' after the key '" + k.scalar + "'");
          ++*ci;
          if (!SkipFlowSpace(li, ci)) return Error(open_line, "a '{' is never closed");
          if (!seen.insert(k.scalar).second)
            return Error(k.line, "key '" + k.scalar + "' appears twice");
          YamlNode v;
          const char n = lines_[*li].text[*ci];
          if (n == ',' || n == '}') {
            v.line = lines_[*li].number;  // "{a: }": null
          } else if (!ParseFlow(li, ci, depth + 1, &v)) {
            return false;
          }
          out->fields.emplace_back(k.scalar, std::move(v));
        }
        if (!SkipFlowSpace(li, ci)) return Error(open_line, std::string("a '") + c + "' is never closed");
        const char sep = lines_[*li].text[*ci];
        if (sep == ',') {
          ++*ci;
        } else if (sep != close) {
          return Error(lines_[*li].number, std::string("expected ',' or '") + close + "', got " +
                                               Quote(lines_[*li].text.substr(*ci)));
        }
      }
    }
    if (c == ']' || c == '}') return Error(l.number, "'" + std::string(1, c) + "' closes nothing");
    if (c == '!') return Error(l.number, "tags inside lists are not supported");
    return ParseFlowScalar(li, ci, /*key=*/false, out);
  }

  bool ParseFlowScalar(size_t* li, size_t* ci, bool key, YamlNode* out) {
    const Line& l = lines_[*li];
    const char c = l.text[*ci];
    if (c == '"' || c == '\'') return ParseQuoted(l, ci, out);
    if (c == '&' || c == '*' || c == '|' || c == '>' || c == '@' || c == '`' || c == '%' || c == '?')
      return Error(l.number, "a value may not start with " + Quote(std::string(1, c)));
    if (c == '[' || c == '{') return Error(l.number, "a list cannot be a key");
    size_t end = *ci;
    while (end < l.text.size()) {
      const char d = l.text[end];
      if (d == ',' || d == '[' || d == ']' || d == '{' || d == '}') break;
      if (d == ':' && (key || end + 1 == l.text.size() || IsBlank(l.text[end + 1]))) break;
      ++end;
    }
    const std::string s(Trim(l.text.substr(*ci, end - *ci)));
    if (s.empty()) return Error(l.number, "expected a value, got " + Quote(l.text.substr(*ci)));
    out->kind = YamlNode::Kind::kScalar;
    out->scalar = s;
    out->line = l.number;
    *ci = end;
    return true;
  }

  std::string path_;
  std::vector<Line> lines_;
  size_t i_ = 0;
  std::string error_;
};

}  // namespace

Result<YamlNode> ParseYaml(const std::string& path, const std::string& text) {
  return Parser(path).Run(text);
}

}  // namespace camloc::io::internal
