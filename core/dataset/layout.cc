#include "core/dataset/layout.h"

#include <cstdio>
#include <tuple>

namespace camloc::dataset {

bool SequenceId::operator<(const SequenceId& o) const {
  return std::tie(garage, time, trajectory, mounting) < std::tie(o.garage, o.time, o.trajectory, o.mounting);
}

std::string GarageDirName(int garage) { return "G" + std::to_string(garage); }

std::string SequenceDirName(const SequenceId& id) {
  return "T" + std::to_string(id.time) + "_J" + std::to_string(id.trajectory) + "_K" + std::to_string(id.mounting);
}

std::string SequenceName(const SequenceId& id) { return GarageDirName(id.garage) + "/" + SequenceDirName(id); }

namespace {
// Reads a non-negative decimal integer at s[*pos], advancing pos.
bool ReadInt(const std::string& s, size_t* pos, int* v) {
  size_t p = *pos;
  long long x = 0;
  while (p < s.size() && s[p] >= '0' && s[p] <= '9' && x < 100000000) x = x * 10 + (s[p++] - '0');
  if (p == *pos || x >= 100000000) return false;
  *pos = p;
  *v = static_cast<int>(x);
  return true;
}
bool Expect(const std::string& s, size_t* pos, char c) {
  if (*pos < s.size() && s[*pos] == c) {
    ++*pos;
    return true;
  }
  return false;
}
}  // namespace

Result<int> ParseGarageDirName(const std::string& d) {
  size_t p = 0;
  int g = 0;
  if (!Expect(d, &p, 'G') || !ReadInt(d, &p, &g) || p != d.size())
    return Result<int>::Error("'" + d + "' is not a garage folder name (expected G<number>)");
  return g;
}

Result<SequenceId> ParseSequenceDirName(const std::string& d, int garage) {
  SequenceId id;
  id.garage = garage;
  size_t p = 0;
  if (Expect(d, &p, 'T') && ReadInt(d, &p, &id.time) && Expect(d, &p, '_') && Expect(d, &p, 'J') &&
      ReadInt(d, &p, &id.trajectory) && Expect(d, &p, '_') && Expect(d, &p, 'K') && ReadInt(d, &p, &id.mounting) &&
      p == d.size())
    return id;
  return Result<SequenceId>::Error("'" + d + "' is not a sequence folder name (expected T<t>_J<j>_K<k>)");
}

Result<SequenceId> ParseSequenceName(const std::string& name) {
  const size_t slash = name.find('/');
  if (slash == std::string::npos)
    return Result<SequenceId>::Error("'" + name + "' is not a sequence name (expected G<i>/T<t>_J<j>_K<k>)");
  auto g = ParseGarageDirName(name.substr(0, slash));
  if (!g.ok()) return Result<SequenceId>::Error("sequence name '" + name + "': " + g.message());
  return ParseSequenceDirName(name.substr(slash + 1), *g);
}

std::string ImageFileName(int frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06d.png", frame);
  return buf;
}

const char* MountingName(int mounting) {
  switch (mounting) {
    case 0: return "forward";
    case 1: return "side-left";
    case 2: return "rear";
    case 3: return "side-right";
    default: return "unknown";
  }
}

}  // namespace camloc::dataset
