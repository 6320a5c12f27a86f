#include "core/base/memory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace camloc {
namespace {

TEST(MemoryTest, LargeBlocksComeFromTheHeapAndStayAfterFree) {
  std::string why;
  const bool applied = RetainFreedMemory(&why);
  std::string again;
  EXPECT_EQ(RetainFreedMemory(&again), applied) << "a second call must report the first one's outcome";
  EXPECT_EQ(again, why);
  if (!applied) GTEST_SKIP() << "not applied: " << why;
#if defined(__GLIBC__)
  constexpr size_t kBlock = 8u << 20;  // far above glibc's default 128 KiB mmap threshold
  const struct mallinfo2 before = mallinfo2();
  char* p = static_cast<char*>(std::malloc(kBlock));
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, kBlock);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblks, before.hblks) << "an 8 MiB block was served by mmap";
  EXPECT_GE(during.arena, kBlock);
  std::free(p);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.fordblks, kBlock) << "the freed block was returned to the system";
#endif
}

}  // namespace
}  // namespace camloc
