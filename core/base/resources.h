// Where camloc's read-only resources (default configs, icons, the bundled model) live, both
// when installed (/usr/share/camloc) and when run from a build tree.
#pragma once

#include <string>

namespace camloc {

// The first existing folder of:
//   1. $CAMLOC_RESOURCE_DIR (when set and non-empty);
//   2. <folder of the running executable>/../share/camloc (the installed layout);
//   3. the source tree's resources/ (fixed at build time).
// Empty when none exists.
std::string ResourceDir();

// ResourceDir() joined with `relative` ("models/default.pt"); empty when there is no
// resource folder. Does not check that the file exists.
std::string ResourcePath(const std::string& relative);

namespace internal {
// ResourceDir's rule with its inputs spelled out (for tests): `env` is the value of
// $CAMLOC_RESOURCE_DIR (nullptr when unset), `exe_path` the running executable's path.
std::string ResolveResourceDir(const char* env, const std::string& exe_path,
                               const std::string& source_resource_dir);
// Path of the running executable (/proc/self/exe), empty when unknown.
std::string ExecutablePath();
}  // namespace internal

}  // namespace camloc
