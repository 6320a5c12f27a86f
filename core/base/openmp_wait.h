// How long OpenMP's idle threads spin, for the programs that run LibTorch and the renderer.
#pragma once

#include <string>

namespace camloc {

// GOMP_SPINCOUNT the programs run with unless the environment says otherwise.
inline constexpr const char* kOpenMpSpinCount = "10000";

// libgomp's idle threads spin after every parallel region before they sleep: 300,000
// iterations (about 3 ms) unless OMP_WAIT_POLICY or GOMP_SPINCOUNT say otherwise. On cores
// shared with other work (a training run, a build, the GUI's own threads) a spinning
// thread holds a core that the thread doing the work needs, and every network call waits
// for the scheduler. camloc-bench-localize with the bundled cascade beside a one-thread
// training run: medians 0.97-1.9 s a frame with libgomp's default, 0.20-0.26 s with
// GOMP_SPINCOUNT=10000, 0.07-0.27 s with OMP_WAIT_POLICY=PASSIVE (no spinning); on the idle
// machine 44.5 ms against 48.4 ms (default) and 51.0 ms (PASSIVE), medians of five rounds
// (README, "Benchmark" under "Localization").
//
// libgomp reads these variables once, when it is loaded, before main(); so when neither is
// set this sets GOMP_SPINCOUNT=kOpenMpSpinCount and executes the program again (its own
// path, the same arguments and environment otherwise). Call it first in main(), before any
// thread starts. It returns (false, the reason in *why) when the environment already sets
// OMP_WAIT_POLICY or GOMP_SPINCOUNT (the user's choice is kept; GOMP_SPINCOUNT=300000 is
// libgomp's default), off Linux, or when the exec fails (the program then goes on with
// libgomp's default).
bool RestartWithShortOpenMpSpin(char** argv, std::string* why = nullptr);

// "OMP_WAIT_POLICY=... GOMP_SPINCOUNT=..." as this process runs ("unset" for either), for
// version reports.
std::string OpenMpWaitSettings();

}  // namespace camloc
