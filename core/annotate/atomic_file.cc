#include "core/annotate/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace camloc::annotate {
namespace {

namespace fs = std::filesystem;

std::string Errno() { return std::strerror(errno); }

std::string TempPrefix(const fs::path& p) { return "." + p.filename().string() + ".tmp."; }

}  // namespace

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  static std::atomic<int> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path tmp = dir / (TempPrefix(target) + std::to_string(::getpid()) + "." +
                              std::to_string(counter.fetch_add(1)));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return Status::Error(path + ": cannot create temporary " + tmp.string() + ": " + Errno());
  FILE* f = ::fdopen(fd, "wb");
  if (!f) {
    const std::string e = Errno();
    ::close(fd);
    ::unlink(tmp.c_str());
    return Status::Error(path + ": fdopen: " + e);
  }
  auto fail = [&](const char* step) {
    const std::string e = Errno();
    if (f) std::fclose(f);
    ::unlink(tmp.c_str());
    return Status::Error(path + ": " + step + " failed: " + e + " (file left unchanged)");
  };
  if (!contents.empty() && std::fwrite(contents.data(), 1, contents.size(), f) != contents.size())
    return fail("write");
  if (std::fflush(f) != 0) return fail("fflush");
  if (::fsync(::fileno(f)) != 0) return fail("fsync");
  const int rc = std::fclose(f);
  f = nullptr;
  if (rc != 0) return fail("close");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return fail("rename");
  // Make the rename itself durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Status::Ok();
}

int RemoveStaleTemporaries(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = TempPrefix(target);
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dot = rest.find('.');
    if (dot == std::string::npos) continue;
    char* end = nullptr;
    const long pid = std::strtol(rest.c_str(), &end, 10);
    if (end != rest.c_str() + dot || pid <= 0) continue;
    if (pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    if (fs::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

Status ReadWholeFile(const std::string& path, std::string* out) {
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::Error(path + ": cannot open: " + Errno());
  out->clear();
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->append(buf, n);
  const bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) return Status::Error(path + ": read error");
  return Status::Ok();
}

}  // namespace camloc::annotate
