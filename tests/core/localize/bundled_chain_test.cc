// The bundled chains (core/localize/bundled_chain.h): every file they name is in the source
// tree's resources/, their stage options fit their stages, and an unknown name is refused
// with the names there are.
#include "core/localize/bundled_chain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace camloc::localize {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

bool Bundled(const std::string& relative) {
  return std::filesystem::is_regular_file(std::string(CAMLOC_SOURCE_DIR) + "/resources/" + relative);
}

TEST(BundledChainTest, EveryChainNamesBundledFilesAndFittingOptions) {
  ASSERT_THAT(BundledChainNames(), ElementsAre("default", "far"));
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

TEST(BundledChainTest, UnknownNameIsRefusedWithTheNames) {
  auto c = BundledChainNamed("fast");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.message(), HasSubstr("unknown chain 'fast'"));
  EXPECT_THAT(c.message(), HasSubstr("default, far"));
}

}  // namespace
}  // namespace camloc::localize
