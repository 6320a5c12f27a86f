#include "core/annotate/annotation_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/annotate/atomic_file.h"
#include "tests/testing/testing.h"

namespace camloc::annotate {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Slurp(const std::string& path) {
  std::string s;
  EXPECT_TRUE(ReadWholeFile(path, &s).ok()) << path;
  return s;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir("camloc-annotate"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File() const { return dir_ + "/annotations.json"; }
  std::string dir_;
};

TEST_F(StoreTest, MissingFileStartsEmptyAndAutosaves) {
  auto store = AnnotationStore::Open(dir_);
  ASSERT_TRUE(store.ok()) << store.message();
  AnnotationStore& s = **store;
  EXPECT_TRUE(s.load_error().ok());
  EXPECT_FALSE(s.save_blocked());
  EXPECT_FALSE(fs::exists(File()));
  ASSERT_TRUE(s.ToggleTag(5, "occlusion").ok());
  ASSERT_TRUE(fs::exists(File()));
  auto on_disk = ReadAnnotationsFile(File());
  ASSERT_TRUE(on_disk.ok()) << on_disk.message();
  EXPECT_EQ(*on_disk, s.set());
  ASSERT_TRUE(s.SetSeverity(5, kSeverityHigh).ok());
  EXPECT_EQ(ReadAnnotationsFile(File())->Get(5).severity, kSeverityHigh);
  EXPECT_FALSE(s.dirty());
  // Reopening reads what was saved.
  auto again = AnnotationStore::Open(dir_);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)->set(), s.set());
}

TEST_F(StoreTest, OpenFailsOnMissingDirectory) {
  auto store = AnnotationStore::Open(dir_ + "/nope");
  ASSERT_FALSE(store.ok());
  EXPECT_THAT(store.message(), HasSubstr("not a directory"));
}

TEST_F(StoreTest, UndoRedo) {
  auto s = AnnotationStore::OpenFile(File());
  EXPECT_FALSE(s->CanUndo());
  ASSERT_TRUE(s->ToggleTag(1, "occlusion").ok());
  ASSERT_TRUE(s->SetSeverity(1, 2).ok());
  ASSERT_TRUE(s->SetNote(1, "truck").ok());
  ASSERT_TRUE(s->ToggleBookmark(2).ok());
  const AnnotationSet full = s->set();
  EXPECT_EQ(s->UndoLabel(), "bookmark frame 2");
  ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set().Find(2), nullptr);
  ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set().Get(1).note, "");
  EXPECT_EQ(s->set().Get(1).severity, 2);
  EXPECT_EQ(ReadAnnotationsFile(File())->Get(1).note, "");  // undo is autosaved too
  ASSERT_TRUE(s->Redo().ok());
  ASSERT_TRUE(s->Redo().ok());
  EXPECT_EQ(s->set(), full);
  EXPECT_FALSE(s->CanRedo());
  // A new edit after an undo drops the redo branch.
  ASSERT_TRUE(s->Undo().ok());
  ASSERT_TRUE(s->SetSeverity(7, 1).ok());
  EXPECT_FALSE(s->CanRedo());
  // Undo everything: back to the empty set.
  while (s->CanUndo()) ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set(), AnnotationSet());
  EXPECT_EQ(*ReadAnnotationsFile(File()), AnnotationSet());
}

TEST_F(StoreTest, RenameAndRemoveTagAreOneUndoStep) {
  auto s = AnnotationStore::OpenFile(File());
  ASSERT_TRUE(s->ToggleTag(1, "occlusion").ok());
  ASSERT_TRUE(s->ToggleTag(2, "occlusion").ok());
  ASSERT_TRUE(s->ToggleTag(2, "motion blur").ok());
  const AnnotationSet before = s->set();
  ASSERT_TRUE(s->RenameTag("occlusion", "occluded").ok());
  EXPECT_FALSE(s->set().HasTagInVocabulary("occlusion"));
  EXPECT_EQ(s->set().FramesWithTag("occluded"), (std::vector<int64_t>{1, 2}));
  // Same position in the vocabulary.
  EXPECT_EQ(s->set().tags()[3], "occluded");
  ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set(), before);
  ASSERT_TRUE(s->RemoveTag("motion blur").ok());
  EXPECT_FALSE(s->set().Get(2).HasTag("motion blur"));
  EXPECT_FALSE(s->set().HasTagInVocabulary("motion blur"));
  ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set(), before);
  // Merge into an existing tag.
  ASSERT_TRUE(s->RenameTag("motion blur", "occlusion").ok());
  EXPECT_EQ(s->set().Get(2).tags, (std::set<std::string>{"occlusion"}));
  ASSERT_TRUE(s->Undo().ok());
  EXPECT_EQ(s->set(), before);
}

TEST_F(StoreTest, NewerVersionIsRefusedAndLeftByteIdentical) {
  const std::string text = "{\"version\": 7, \"frames\": [], \"future\": {\"x\": 1}}\n";
  WriteText(File(), text);
  auto store = AnnotationStore::Open(dir_);
  ASSERT_TRUE(store.ok());
  AnnotationStore& s = **store;
  EXPECT_EQ(s.load_error_kind(), LoadErrorKind::kNewerVersion);
  EXPECT_THAT(s.load_error().message(), HasSubstr("version 7 is newer"));
  EXPECT_TRUE(s.save_blocked());
  // Edits work in memory but are not saved over the file.
  const Status st = s.ToggleTag(3, "occlusion");
  EXPECT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("kept untouched"));
  EXPECT_TRUE(s.set().Get(3).HasTag("occlusion"));
  EXPECT_FALSE(s.Undo().ok());
  EXPECT_FALSE(s.Save().ok());
  EXPECT_EQ(Slurp(File()), text);
  // Until the user explicitly chooses to overwrite.
  ASSERT_TRUE(s.AllowOverwrite().ok());
  EXPECT_EQ(Slurp(File() + ".rejected"), text);
  EXPECT_EQ(*ReadAnnotationsFile(File()), s.set());
}

TEST_F(StoreTest, MalformedFileIsReportedWithOffsetAndKept) {
  const std::string text = "{\"version\": 1, \"frames\": [ {\"frame\": 1, \"note\": \"cut off";
  WriteText(File(), text);
  auto s = AnnotationStore::OpenFile(File());
  EXPECT_EQ(s->load_error_kind(), LoadErrorKind::kMalformed);
  EXPECT_THAT(s->load_error().message(), HasSubstr(File()));
  EXPECT_THAT(s->load_error().message(), HasSubstr("at byte"));
  EXPECT_FALSE(s->SetBookmark(1, true).ok());
  EXPECT_EQ(Slurp(File()), text);
}

TEST_F(StoreTest, WrongTypesAreReportedAndKept) {
  const std::string text = "{\"version\": 1, \"frames\": [{\"frame\": 1, \"severity\": \"very\"}]}";
  WriteText(File(), text);
  auto s = AnnotationStore::OpenFile(File());
  EXPECT_EQ(s->load_error_kind(), LoadErrorKind::kSchema);
  EXPECT_THAT(s->load_error().message(), HasSubstr("/frames/0/severity"));
  EXPECT_FALSE(s->SetBookmark(1, true).ok());
  EXPECT_EQ(Slurp(File()), text);
}

TEST_F(StoreTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  // pid 0x7ffffff0 does not exist on any ordinary system.
  const std::string stale = dir_ + "/.annotations.json.tmp.2147483632.0";
  const std::string mine = dir_ + "/.annotations.json.tmp." + std::to_string(::getpid()) + ".99";
  WriteText(stale, "{");
  WriteText(mine, "{");
  auto s = AnnotationStore::OpenFile(File());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(mine));
}

TEST_F(StoreTest, ManualSaveWhenAutosaveOff) {
  auto s = AnnotationStore::OpenFile(File());
  s->set_autosave(false);
  ASSERT_TRUE(s->SetNote(2, "x").ok());
  EXPECT_TRUE(s->dirty());
  EXPECT_FALSE(fs::exists(File()));
  ASSERT_TRUE(s->Save().ok());
  EXPECT_FALSE(s->dirty());
  EXPECT_EQ(ReadAnnotationsFile(File())->Get(2).note, "x");
}

}  // namespace
}  // namespace camloc::annotate
