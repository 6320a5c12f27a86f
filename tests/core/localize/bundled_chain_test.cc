// The bundled chains (core/localize/bundled_chain.h): every file they name is in the source
// tree's resources/, their stage options fit their stages, an unknown name is refused
// with the names there are, and ResolvedBundledChain finds the files in the resource folder
// or names the one missing.
#include "core/localize/bundled_chain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace camloc::localize {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

bool Bundled(const std::string& relative) {
  return std::filesystem::is_regular_file(std::string(CAMLOC_SOURCE_DIR) + "/resources/" + relative);
}

TEST(BundledChainTest, EveryChainNamesBundledFilesAndFittingOptions) {
  ASSERT_THAT(BundledChainNames(), ElementsAre("default", "far", "side", "side-far"));
  for (const std::string& name : BundledChainNames()) {
    SCOPED_TRACE(name);
    auto c = BundledChainNamed(name);
    ASSERT_TRUE(c.ok()) << c.message();
    EXPECT_EQ(c->name, name);
    EXPECT_FALSE(c->description.empty());
    EXPECT_TRUE(Bundled(c->first)) << c->first;
    ASSERT_FALSE(c->refine.empty());
    EXPECT_EQ(c->refine_iterations.size(), c->refine.size());
    for (int it : c->refine_iterations) EXPECT_GT(it, 0);
    ASSERT_FALSE(c->translation.empty());
    ASSERT_EQ(c->forward.size(), 1u);
    for (const auto* list : {&c->refine, &c->translation, &c->forward})
      for (const std::string& f : *list) EXPECT_TRUE(Bundled(f)) << f;
  }
}

TEST(BundledChainTest, FarChainStartsWideWithOneCandidateAndMoreRefineIterations) {
  auto d = BundledChainNamed("default"), f = BundledChainNamed("far");
  ASSERT_TRUE(d.ok() && f.ok());
  EXPECT_EQ(d->first, "models/enforcenet.pt");
  EXPECT_EQ(d->candidates, -1);  // the localizer's default, 4 scored by the value
  EXPECT_THAT(d->refine_iterations, ElementsAre(1, 1));
  EXPECT_EQ(f->first, "models/enforcenet-wide.pt");
  EXPECT_EQ(f->candidates, 1);
  EXPECT_THAT(f->refine_iterations, ElementsAre(3, 3));
  // Both end with the same refine, translation and forward stages.
  EXPECT_EQ(d->refine, f->refine);
  EXPECT_EQ(d->translation, f->translation);
  EXPECT_EQ(d->forward, f->forward);
  EXPECT_EQ(d->translation.size(), 8u);
  EXPECT_EQ(d->translation.back(), "models/enforcenet-translate480.pt");
}

// The side chains are the default and far chains' shapes, stage for stage, with every file
// its side-camera version: the same options, no file of the forward camera's chains.
TEST(BundledChainTest, SideChainsAreTheForwardShapesWithTheSideFiles) {
  const auto side_of = [](const std::string& file) {
    const std::string prefix = "models/enforcenet";
    EXPECT_EQ(file.rfind(prefix, 0), 0u) << file;
    return prefix + "-side" + file.substr(prefix.size());  // enforcenet.pt -> enforcenet-side.pt
  };
  const auto sides = [&](const std::vector<std::string>& files) {
    std::vector<std::string> out;
    for (const std::string& f : files) out.push_back(side_of(f));
    return out;
  };
  for (const auto& [forward, side] : {std::pair<std::string, std::string>{"default", "side"}, {"far", "side-far"}}) {
    SCOPED_TRACE(side);
    auto d = BundledChainNamed(forward), s = BundledChainNamed(side);
    ASSERT_TRUE(d.ok() && s.ok());
    EXPECT_EQ(s->first, side_of(d->first));
    EXPECT_EQ(s->candidates, d->candidates);
    EXPECT_EQ(s->refine_iterations, d->refine_iterations);
    EXPECT_EQ(s->refine, sides(d->refine));
    EXPECT_EQ(s->translation, sides(d->translation));
    EXPECT_EQ(s->forward, sides(d->forward));
    EXPECT_THAT(s->refine, ElementsAre("models/enforcenet-side-refine.pt", "models/enforcenet-side-refine2.pt"));
    EXPECT_EQ(s->translation.back(), "models/enforcenet-side-translate480.pt");
    EXPECT_NE(s->description, d->description);
  }
  EXPECT_EQ(BundledChainNamed("side")->first, "models/enforcenet-side.pt");
  EXPECT_EQ(BundledChainNamed("side-far")->first, "models/enforcenet-side-wide.pt");
}

// Each chain for guesses within 0.5 m names the far chain with its own later stages (the
// GUI's wide model beside it, and what the GUI opens); the far chains name none.
TEST(BundledChainTest, EachNearChainNamesTheFarChainWithItsLaterStages) {
  std::vector<std::string> near, named;
  for (const std::string& name : BundledChainNames()) {
    SCOPED_TRACE(name);
    auto c = BundledChainNamed(name);
    ASSERT_TRUE(c.ok());
    if (c->far_chain.empty()) continue;
    near.push_back(name);
    named.push_back(c->far_chain);
    auto far = BundledChainNamed(c->far_chain);
    ASSERT_TRUE(far.ok()) << c->far_chain;
    EXPECT_TRUE(far->far_chain.empty()) << far->far_chain;
    EXPECT_EQ(far->candidates, 1);
    EXPECT_NE(far->first, c->first);
    EXPECT_EQ(far->refine, c->refine);
    EXPECT_EQ(far->translation, c->translation);
    EXPECT_EQ(far->forward, c->forward);
  }
  // Every chain is a near one or the far one of a near one.
  EXPECT_THAT(near, ElementsAre("default", "side"));
  EXPECT_THAT(named, ElementsAre("far", "side-far"));
}

TEST(BundledChainTest, UnknownNameIsRefusedWithTheNames) {
  auto c = BundledChainNamed("fast");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.message(), HasSubstr("unknown chain 'fast'"));
  EXPECT_THAT(c.message(), HasSubstr("default, far, side, side-far"));
}

// CAMLOC_RESOURCE_DIR set for a test, put back as it was at the end.
class ResourceDirFor {
 public:
  explicit ResourceDirFor(const std::string& dir) {
    if (const char* env = std::getenv("CAMLOC_RESOURCE_DIR")) before_ = env;
    setenv("CAMLOC_RESOURCE_DIR", dir.c_str(), 1);
  }
  ~ResourceDirFor() { before_ ? setenv("CAMLOC_RESOURCE_DIR", before_->c_str(), 1) : unsetenv("CAMLOC_RESOURCE_DIR"); }

 private:
  std::optional<std::string> before_;
};

TEST(BundledChainTest, ResolvedChainHoldsThePathsOfTheResourceFoldersFiles) {
  const std::string resources = std::string(CAMLOC_SOURCE_DIR) + "/resources";
  const ResourceDirFor env(resources);
  for (const std::string& name : BundledChainNames()) {
    SCOPED_TRACE(name);
    auto named = BundledChainNamed(name);
    auto resolved = ResolvedBundledChain(name);
    ASSERT_TRUE(named.ok() && resolved.ok()) << resolved.message();
    EXPECT_EQ(resolved->first, resources + "/" + named->first);
    const std::vector<std::string>* lists[][2] = {{&named->refine, &resolved->refine},
                                                  {&named->translation, &resolved->translation},
                                                  {&named->forward, &resolved->forward}};
    for (const auto& [from, to] : lists) {
      ASSERT_EQ(from->size(), to->size());
      for (size_t i = 0; i < from->size(); ++i) EXPECT_EQ((*to)[i], resources + "/" + (*from)[i]);
    }
    // The options are the chain's own.
    EXPECT_EQ(resolved->refine_iterations, named->refine_iterations);
    EXPECT_EQ(resolved->candidates, named->candidates);
  }
}

TEST(BundledChainTest, ResolvedChainNamesTheMissingFileOrTheUnknownName) {
  const std::string empty = (std::filesystem::path(testing::TempDir()) / "camloc-no-models").lexically_normal().string();
  std::filesystem::create_directories(empty);
  const ResourceDirFor env(empty);
  auto c = ResolvedBundledChain("far");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.message(), HasSubstr(empty + "/models/enforcenet-wide.pt: no such model file"));
  auto unknown = ResolvedBundledChain("fast");
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.message(), HasSubstr("unknown chain 'fast'"));
}

// A partial install: each list as far as its files go, the first missing file of each named.
TEST(BundledChainTest, PresentChainStopsEachListAtItsFirstMissingFile) {
  const std::string dir = (std::filesystem::path(testing::TempDir()) / "camloc-some-models").lexically_normal().string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/models");
  const auto named = BundledChainNamed("default");
  ASSERT_TRUE(named.ok());
  // The first model, the first refine model, the translation stages up to the 480x360 one
  // (not it), and no forward model.
  std::vector<std::string> files{named->first, named->refine[0]};
  for (const std::string& t : named->translation)
    if (t.find("480") == std::string::npos) files.push_back(t);
  for (const std::string& f : files) std::ofstream(dir + "/" + f) << "x";
  const ResourceDirFor env(dir);
  const PresentChain p = PresentBundledChain("default");
  EXPECT_EQ(p.chain.first, dir + "/" + named->first);
  EXPECT_EQ(p.chain.refine, std::vector<std::string>{dir + "/" + named->refine[0]});
  ASSERT_EQ(p.chain.translation.size(), 5u);  // translate320, fine, finer three times
  EXPECT_EQ(p.chain.translation.back(), dir + "/" + named->translation[4]);
  EXPECT_TRUE(p.chain.forward.empty());
  EXPECT_EQ(p.missing, (std::vector<std::string>{dir + "/" + named->refine[1], dir + "/" + named->translation[5],
                                                 dir + "/" + named->forward[0]}));
  // Complete in the source tree's resources.
  const ResourceDirFor complete(std::string(CAMLOC_SOURCE_DIR) + "/resources");
  const PresentChain all = PresentBundledChain("default");
  EXPECT_TRUE(all.missing.empty());
  EXPECT_EQ(all.chain.translation.size(), named->translation.size());
  const PresentChain unknown = PresentBundledChain("fast");
  EXPECT_TRUE(unknown.chain.first.empty() && unknown.chain.translation.empty());
  ASSERT_EQ(unknown.missing.size(), 1u);
  EXPECT_THAT(unknown.missing.front(), HasSubstr("unknown chain 'fast'"));
}

}  // namespace
}  // namespace camloc::localize
