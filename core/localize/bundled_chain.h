// The bundled localizer chains: which of the bundled model files (resources/models) run in
// which stage, and the stage options that go with them. `camloc-cli localize --chain NAME`
// and the GUI (started without --model) build their localizers from these, so that both
// run what the README measures.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"

namespace camloc::localize {

struct BundledChain {
  std::string name;
  // Model files relative to the resource folder (camloc::ResourcePath), in stage order.
  std::string first;                      // the first stage (candidates scored by the value)
  std::vector<std::string> refine;        // the refine stages, plain regression
  std::vector<int> refine_iterations;     // one per refine stage
  int candidates = -1;                    // the first stage's candidates (-1: the localizer's default, 4)
  // Every chain runs the Manhattan rotation stage after the refine stages.
  std::vector<std::string> translation;   // the translation stages (a file may repeat)
  std::vector<std::string> forward;       // the forward stages after them
  std::string description;                // one line, for --help and the logs
  // The chain for far guesses whose later stages are this chain's ("far" for "default",
  // "side-far" for "side"; empty for the far chains themselves): the GUI opens its first
  // stage as the wide model beside this chain.
  std::string far_chain;
};

// "default" (guesses within about 0.5 m / 5 deg), "far" (about 2 m / 10 deg: the wide
// first stage, one candidate, the refine stages three iterations each), "side" (the
// default chain's stages with networks fine-tuned on forward and side-mounted cameras) and
// "side-far" (the far chain's stages and options with the side networks, its wide first
// stage fine-tuned on both mountings too).
std::vector<std::string> BundledChainNames();
// The chain of that name; an error that lists the names otherwise.
Result<BundledChain> BundledChainNamed(const std::string& name);
// The same chain with every model file resolved in the resource folder (ResourcePath):
// paths to files that exist. An error naming the missing file, or saying there is no
// resource folder (CAMLOC_RESOURCE_DIR chooses it), otherwise.
Result<BundledChain> ResolvedBundledChain(const std::string& name);

// What of a chain the resource folder holds, as the GUI opens it at start-up: every list
// (first, refine, translation, forward) with paths resolved and cut before its first
// missing file, so that a partial install still localizes with the stages before it;
// `missing` names those first missing files (empty: the chain is complete). No resource
// folder or an unknown name: every list empty, `missing` saying why.
// ResolvedBundledChain is this with a missing file refused.
struct PresentChain {
  BundledChain chain;
  std::vector<std::string> missing;
};
PresentChain PresentBundledChain(const std::string& name);

}  // namespace camloc::localize
