// `camloc-cli version`: the same as --version, plus the library versions, for bug reports.
#include <Eigen/Core>
#include <cstdio>
#include <string>

#include "core/base/openmp_wait.h"
#include "tools/command.h"
#include "tools/version.h"

namespace camloc::cli {
namespace {
CommandRegistrar registrar("version", 0, [](CLI::App& app) {
  app.description("Print camloc's version and the versions of the libraries it was built with");
  return []() {
    std::printf("camloc %s\nEigen %d.%d.%d\n", kVersion, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION,
                EIGEN_MINOR_VERSION);
    std::printf("%s\n", OpenMpWaitSettings().c_str());
    return 0;
  };
});
}  // namespace
}  // namespace camloc::cli
