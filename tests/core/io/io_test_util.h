// Small helpers for the core/io tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/testing/testing.h"

namespace camloc::io::test {

// A temporary folder removed at the end of the test.
class TempDir {
 public:
  TempDir() : path_(camloc::testing::MakeTempDir("camloc-io")) {}
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string File(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }
  // Names of the files in the folder (to check that writers leave no temporaries).
  std::vector<std::string> Files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(path_))
      out.push_back(e.path().filename().string());
    return out;
  }

 private:
  std::string path_;
};

inline std::string WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace camloc::io::test
