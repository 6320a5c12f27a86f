// Killing the process at any moment of an autosave leaves the old or the new annotations,
// never a torn file: a child saves a large annotation file in a loop and is SIGKILLed at
// random moments, several times.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "core/annotate/annotation_store.h"
#include "core/annotate/atomic_file.h"
#include "tests/testing/testing.h"

namespace camloc::annotate {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 8000;

AnnotationSet Base() {
  AnnotationSet s;
  for (int i = 0; i < kFrames; ++i) {
    FrameAnnotation a;
    a.frame = i;
    a.severity = i % 4;
    a.bookmark = i % 3 == 0;
    a.note = "frame " + std::to_string(i) + ": the truck occludes the left half of the image";
    if (i % 2) a.tags.insert("occlusion");
    if (i % 5 == 0) a.tags.insert("dynamic object");
    s.Put(a);
  }
  return s;
}

std::string GenerationNote(int64_t g) { return "generation " + std::to_string(g); }

// Child: open the store and save one generation after the other until killed.
// After its first save it writes one byte to `ready_fd`.
[[noreturn]] void SaveForever(const std::string& path, int64_t first_generation, int ready_fd) {
  auto store = AnnotationStore::OpenFile(path);
  if (!store->load_error().ok()) _exit(3);
  for (int64_t g = first_generation;; ++g) {
    if (!store->SetNote(0, GenerationNote(g)).ok()) _exit(4);
    if (ready_fd >= 0) {
      const char c = 1;
      if (::write(ready_fd, &c, 1) != 1) _exit(5);
      ::close(ready_fd);
      ready_fd = -1;
    }
  }
}

TEST(AtomicSave, SurvivesSigkillDuringWriting) {
  const std::string dir = testing::MakeTempDir("camloc-atomic");
  const std::string path = dir + "/annotations.json";
  const AnnotationSet base = Base();
  ASSERT_TRUE(WriteFileAtomic(path, AnnotationsToJson(base)).ok());
  const size_t file_size = fs::file_size(path);
  ASSERT_GT(file_size, 500u * 1000u);  // large enough that a kill lands mid-write

  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_ms(0, 120);
  int64_t last_generation = -1;
  int rounds_with_torn_temporary = 0;
  const int kRounds = 6;
  for (int round = 0; round < kRounds; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      SaveForever(path, last_generation + 1, fds[1]);
    }
    ::close(fds[1]);
    char c = 0;
    ASSERT_EQ(::read(fds[0], &c, 1), 1) << "the child did not save";
    ::close(fds[0]);
    // A random moment within the next few saves.
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(rng)));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int wstatus = 0;
    ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(wstatus)) << "child exited by itself with " << WEXITSTATUS(wstatus);

    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(".annotations.json.tmp.", 0) == 0) ++rounds_with_torn_temporary;

    // The file parses and is one whole generation: the base set with frame 0's note replaced.
    auto on_disk = ReadAnnotationsFile(path);
    ASSERT_TRUE(on_disk.ok()) << "round " << round << ": " << on_disk.message();
    const std::string note = on_disk->Get(0).note;
    int64_t g = -1;
    if (note != base.Get(0).note) {
      ASSERT_EQ(note.rfind("generation ", 0), 0u) << note;
      g = std::stoll(note.substr(11));
    }
    AnnotationSet expected = base;
    if (g >= 0) {
      FrameAnnotation a = expected.Get(0);
      a.note = GenerationNote(g);
      expected.Put(a);
    }
    ASSERT_TRUE(*on_disk == expected) << "round " << round << ": file is not a complete generation";
    EXPECT_GE(g, last_generation) << "the file went back in time";
    last_generation = g;
  }
  // The children did save (the test would prove nothing otherwise).
  EXPECT_GT(last_generation, 0);
  // Informational: how often the kill caught a temporary being written.
  std::printf("kills during a write (temporary left): %d of %d\n", rounds_with_torn_temporary, kRounds);
  // Opening the store cleans the temporaries of the dead children.
  auto store = AnnotationStore::OpenFile(path);
  EXPECT_TRUE(store->load_error().ok());
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_NE(e.path().filename().string().rfind(".annotations.json.tmp.", 0), 0u) << e.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace camloc::annotate
