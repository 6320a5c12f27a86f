#include "core/localize/bundled_chain.h"

#include <filesystem>
#include <utility>

#include "core/base/resources.h"

namespace camloc::localize {
namespace {

// The stages after the first, in every chain: the two refine stages, then (after the
// Manhattan stage) the 320x240 translation stage, its fine and finer versions (the finer
// three times), the 480x360 stage three times, and the 640x480 forward stage (README,
// "Localization accuracy"). `m` is the files' common prefix: "models/enforcenet" for the
// forward camera's networks, "models/enforcenet-side" for those also trained on
// side-mounted cameras (resources/models/README.md, "Side-mounted cameras").
void AddLaterStages(BundledChain* c, const std::string& m) {
  c->refine = {m + "-refine.pt", m + "-refine2.pt"};
  const std::string finer = m + "-translate320-finer.pt", at480 = m + "-translate480.pt";
  c->translation = {m + "-translate320.pt", m + "-translate320-fine.pt", finer, finer, finer, at480, at480, at480};
  c->forward = {m + "-forward640.pt"};
}

}  // namespace

std::vector<std::string> BundledChainNames() { return {"default", "far", "side", "side-far"}; }

Result<BundledChain> BundledChainNamed(const std::string& name) {
  BundledChain c;
  c.name = name;
  // The side chains are the default and far chains with every network its side-camera version.
  const bool side = name == "side" || name == "side-far";
  const std::string m = side ? "models/enforcenet-side" : "models/enforcenet";
  if (name == "default" || name == "side") {
    c.first = m + ".pt";
    c.refine_iterations = {1, 1};
    c.far_chain = side ? "side-far" : "far";
    c.description = side ? "a side-mounted camera, guesses within about 0.5 m / 5 deg: the default chain with networks "
                           "also trained on side cameras"
                         : "guesses within about 0.5 m / 5 deg: the bundled model (4 candidates), both refine stages "
                           "once, the Manhattan stage, the translation and forward stages";
  } else if (name == "far" || name == "side-far") {
    c.first = m + "-wide.pt";
    c.candidates = 1;
    c.refine_iterations = {3, 3};
    c.description = side ? "a side-mounted camera, guesses off by up to about 2 m / 10 deg (it leaves about half a "
                           "metre at the median): the far chain with networks also trained on side cameras"
                         : "guesses within about 2 m / 10 deg: the wide first stage (1 candidate), both refine stages "
                           "three times, the Manhattan stage, the translation and forward stages";
  } else {
    std::string names;
    for (const std::string& n : BundledChainNames()) names += (names.empty() ? "" : ", ") + n;
    return Result<BundledChain>::Error("unknown chain '" + name + "' (the bundled chains: " + names + ")");
  }
  AddLaterStages(&c, m);
  return c;
}

Result<BundledChain> ResolvedBundledChain(const std::string& name) {
  using R = Result<BundledChain>;
  if (auto named = BundledChainNamed(name); !named.ok()) return named;
  const std::string dir = ResourceDir();
  if (dir.empty()) return R::Error("no resource folder with the bundled models (set CAMLOC_RESOURCE_DIR)");
  // The first missing file of the first list that lacks one, in stage order.
  PresentChain present = PresentBundledChain(name);
  if (!present.missing.empty())
    return R::Error(present.missing.front() + ": no such model file (the bundled models are in " + dir +
                    "/models; CAMLOC_RESOURCE_DIR chooses the folder)");
  return std::move(present.chain);
}

PresentChain PresentBundledChain(const std::string& name) {
  PresentChain p;
  auto named = BundledChainNamed(name);
  if (!named.ok()) {
    p.missing.push_back(named.message());
    return p;
  }
  p.chain = *named;
  const std::string dir = ResourceDir();
  if (dir.empty()) {
    p.chain.first.clear();
    p.chain.refine.clear();
    p.chain.translation.clear();
    p.chain.forward.clear();
    p.missing.push_back("no resource folder with the bundled models (set CAMLOC_RESOURCE_DIR)");
    return p;
  }
  const auto present = [&p](std::vector<std::string>* files) {
    for (size_t i = 0; i < files->size(); ++i) {
      std::string& file = (*files)[i];
      file = ResourcePath(file);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(file, ec)) {
        p.missing.push_back(file);
        files->resize(i);
        return;
      }
    }
  };
  std::vector<std::string> first{p.chain.first};
  present(&first);
  p.chain.first = first.empty() ? std::string() : first.front();
  for (std::vector<std::string>* list : {&p.chain.refine, &p.chain.translation, &p.chain.forward}) present(list);
  return p;
}

}  // namespace camloc::localize
