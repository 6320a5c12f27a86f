#include "core/io/io_util.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace camloc::io::internal {
namespace fs = std::filesystem;

std::string Extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Status ReadFileToString(const std::string& path, std::string* out) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Status::Error(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  *out = std::move(s).str();
  return Status::Ok();
}

namespace {

std::string TempPathFor(const std::string& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}());
  const fs::path p(path);
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp%08llx",
                static_cast<unsigned long long>(rng() & 0xffffffffULL));
  // Keep the extension last: some writers (OpenCV) choose the format by it.
  const fs::path name = "." + p.stem().string() + suffix + p.extension().string();
  return (p.parent_path() / name).string();
}

// fsync of the file and of its directory, so the rename survives a crash.
Status SyncAndRename(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0) {
    std::remove(tmp.c_str());
    return Status::Error(path + ": cannot reopen temporary file " + tmp + ": " + std::strerror(errno));
  }
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) {
    std::remove(tmp.c_str());
    return Status::Error(path + ": fsync failed: " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    return Status::Error(path + ": cannot rename temporary file into place: " + err);
  }
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Status::Ok();
}

Status CheckParentDir(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    return Status::Error(path + ": directory " + parent.string() + " does not exist");
  return Status::Ok();
}

}  // namespace

Status WriteFileAtomic(const std::string& path, const std::function<Status(std::ostream&)>& write,
                       bool binary) {
  CAMLOC_RETURN_IF_ERROR(CheckParentDir(path));
  const std::string tmp = TempPathFor(path);
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) return Status::Error(path + ": cannot create " + tmp + ": " + std::strerror(errno));
    Status st = write(out);
    out.flush();
    if (st.ok() && !out) st = Status::Error(path + ": write failed (disk full?)");
    if (!st.ok()) {
      out.close();
      std::remove(tmp.c_str());
      return st;
    }
  }
  return SyncAndRename(tmp, path);
}

Status WriteViaTempPath(const std::string& path,
                        const std::function<Status(const std::string&)>& write) {
  CAMLOC_RETURN_IF_ERROR(CheckParentDir(path));
  const std::string tmp = TempPathFor(path);
  Status st = write(tmp);
  if (!st.ok()) {
    std::remove(tmp.c_str());
    return st;
  }
  return SyncAndRename(tmp, path);
}

std::vector<std::string_view> Split(std::string_view s, std::string_view delims) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && delims.find(s[i]) != std::string_view::npos) ++i;
    if (i >= s.size()) break;
    size_t j = i;
    while (j < s.size() && delims.find(s[j]) == std::string_view::npos) ++j;
    out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitCsv(std::string_view s) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    out.push_back(Trim(s.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool ParseDouble(std::string_view s, double* v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool ParseInt64(std::string_view s, int64_t* v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string Quote(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > kMax) out += "...";
  return out + "'";
}

bool LineReader::Next(std::string_view* line) {
  if (pos_ >= text_.size()) return false;
  line_start_ = pos_;
  size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  std::string_view l = text_.substr(pos_, end - pos_);
  if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
  pos_ = end + 1;
  ++line_number_;
  *line = l;
  return true;
}

}  // namespace camloc::io::internal
