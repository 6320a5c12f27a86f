#include "tests/testing/testing.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <filesystem>
#include <stdexcept>

namespace camloc::testing {


std::string RealDataPath(const std::string& relative) {
  const char* env = std::getenv("CAMLOC_REAL_DATA_DIR");
  return std::string(env ? env : CAMLOC_REAL_DATA_DIR_VALUE) + "/" + relative;
}

std::string TestDataPath(const std::string& relative) {
  return std::string(CAMLOC_TEST_DATA_DIR_VALUE) + "/" + relative;
}

std::string MakeTempDir(const std::string& prefix) {
  namespace fs = std::filesystem;
  std::random_device rd;
  for (int i = 0; i < 100; ++i) {
    fs::path p = fs::temp_directory_path() / (prefix + "-" + std::to_string(rd()));
    if (fs::create_directory(p)) return p.string();
  }
  throw std::runtime_error("cannot create a temporary directory");
}

Pose RandomPose(std::mt19937_64& rng, double t_range) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-t_range, t_range);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return Pose(q.normalized(), Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

int RunCommand(const std::string& command, std::string* output) {
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return -1;
  std::string text;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
  const int status = ::pclose(p);
  if (output) *output = std::move(text);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace camloc::testing
