#include "core/io/point_cloud_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <malloc.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <random>

#include "tests/core/io/io_test_util.h"
#include "tests/testing/testing.h"

// Heap accounting for the memory test: every operator new/delete of this binary is counted
// (malloc_usable_size, so no header is needed), and the peak can be reset.
namespace {
std::atomic<int64_t> g_heap_now{0};
std::atomic<int64_t> g_heap_peak{0};
void* CountedAlloc(size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (!p) throw std::bad_alloc();
  const int64_t now = g_heap_now += static_cast<int64_t>(malloc_usable_size(p));
  int64_t peak = g_heap_peak.load();
  while (now > peak && !g_heap_peak.compare_exchange_weak(peak, now)) {
  }
  return p;
}
void CountedFree(void* p) {
  if (!p) return;
  g_heap_now -= static_cast<int64_t>(malloc_usable_size(p));
  std::free(p);
}
}  // namespace
void* operator new(size_t n) { return CountedAlloc(n); }
void* operator new[](size_t n) { return CountedAlloc(n); }
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, size_t) noexcept { CountedFree(p); }

namespace camloc::io {
namespace {

using camloc::testing::RealDataPath;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using test::TempDir;
using test::WriteText;

PointCloud RandomCloud(size_t n, bool with_intensity, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-80.f, 80.f), i(0.f, 1.f);
  PointCloud c;
  c.reserve(n, with_intensity);
  for (size_t k = 0; k < n; ++k) {
    c.xyz.emplace_back(u(rng), u(rng), u(rng) * 0.1f);
    if (with_intensity) c.intensity.push_back(i(rng));
  }
  return c;
}

void ExpectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.has_intensity(), b.has_intensity());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.xyz[k], b.xyz[k]) << "point " << k;
    if (a.has_intensity()) ASSERT_EQ(a.intensity[k], b.intensity[k]) << "point " << k;
  }
}

size_t FileSize(const std::string& path) { return std::filesystem::file_size(path); }

// ---- real files -------------------------------------------------------------------------

TEST(PointCloudIo, RealVelodynePcdsMatchPcl) {
  const std::pair<const char*, size_t> files[] = {{"velodyne_pcd/251370668.pcd", 69088},
                                                  {"velodyne_pcd/251371071.pcd", 69792}};
  for (const auto& [name, count] : files) {
    const std::string path = RealDataPath(name);
    PointCloudFileInfo info;
    auto cloud = ReadPointCloud(path, &info);
    ASSERT_TRUE(cloud.ok()) << cloud.message();
    EXPECT_EQ(info.format, "pcd-binary");
    EXPECT_THAT(info.fields, ElementsAre("x", "y", "z", "intensity"));
    EXPECT_EQ(info.points_in_file, count);
    EXPECT_EQ(info.dropped_non_finite, 0u);
    ASSERT_EQ(cloud->size(), count);
    ASSERT_TRUE(cloud->has_intensity());
    // PCL's own reader as the reference.
    pcl::PointCloud<pcl::PointXYZI> ref;
    ASSERT_EQ(pcl::io::loadPCDFile(path, ref), 0);
    ASSERT_EQ(ref.size(), count);
    for (size_t k = 0; k < count; ++k) {
      ASSERT_EQ(cloud->xyz[k], ref[k].getVector3fMap()) << name << " point " << k;
      ASSERT_EQ(cloud->intensity[k], ref[k].intensity) << name << " point " << k;
    }
  }
}

TEST(PointCloudIo, RealPlyMapsScalarIntensity) {
  PointCloudFileInfo info;
  auto ply = ReadPointCloud(RealDataPath("ply_pair/target.ply"), &info);
  ASSERT_TRUE(ply.ok()) << ply.message();
  EXPECT_EQ(info.format, "ply");
  EXPECT_THAT(info.fields, ElementsAre("x", "y", "z", "scalar_intensity"));
  EXPECT_EQ(info.points_in_file, 69088u);
  ASSERT_TRUE(ply->has_intensity());
  // The same cloud as 251370668.pcd (README of the data).
  auto pcd = ReadPointCloud(RealDataPath("velodyne_pcd/251370668.pcd"));
  ASSERT_TRUE(pcd.ok());
  ASSERT_EQ(ply->size(), pcd->size());
  float max_xyz = 0, max_i = 0;
  for (size_t k = 0; k < ply->size(); ++k) {
    max_xyz = std::max(max_xyz, (ply->xyz[k] - pcd->xyz[k]).cwiseAbs().maxCoeff());
    max_i = std::max(max_i, std::abs(ply->intensity[k] - pcd->intensity[k]));
  }
  EXPECT_LT(max_xyz, 1e-5f);
  EXPECT_LT(max_i, 1e-5f);
  float lo, hi;
  lo = *std::min_element(ply->intensity.begin(), ply->intensity.end());
  hi = *std::max_element(ply->intensity.begin(), ply->intensity.end());
  EXPECT_LT(lo, hi);  // real values, not an empty or constant channel
}

// The body-size check counts every element, so a mesh's faces must not make a complete
// file look truncated, and a file exactly as long as its smallest body must load.
TEST(PointCloudIo, PlyWithFacesAndShortestAsciiBodyLoad) {
  TempDir dir;
  const std::string ascii = WriteText(
      dir.File("mesh.ply"),
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 2\n3 0 1 2\n");
  auto cloud = ReadPointCloud(ascii);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  ASSERT_EQ(cloud->size(), 3u);
  EXPECT_EQ(cloud->xyz[2], Eigen::Vector3f(0, 1, 2));

  std::string body;
  for (float v : {1.f, 2.f, 3.f, 4.f, 5.f, 6.f}) body.append(reinterpret_cast<const char*>(&v), 4);
  body += std::string("\x03\0\0\0\0\x01\0\0\0\x01\0\0\0", 13);  // one face: 3 indices
  const std::string binary = WriteText(
      dir.File("mesh_binary.ply"),
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" + body);
  cloud = ReadPointCloud(binary);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_EQ(cloud->xyz[1], Eigen::Vector3f(4, 5, 6));

  // The shortest ascii body: one character a value, no newline at the end.
  const std::string shortest = WriteText(
      dir.File("shortest.ply"),
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "end_header\n1 2 3\n4 5 6");
  cloud = ReadPointCloud(shortest);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  EXPECT_EQ(cloud->size(), 2u);
}

TEST(PointCloudIo, RealKittiBins) {
  for (const char* name : {"kitti_object/velodyne/000000.bin", "kitti_object/velodyne/000001.bin",
                           "kitti_object/velodyne/000002.bin"}) {
    const std::string path = RealDataPath(name);
    PointCloudFileInfo info;
    auto cloud = ReadPointCloud(path, &info);
    ASSERT_TRUE(cloud.ok()) << cloud.message();
    EXPECT_EQ(info.format, "kitti-bin");
    EXPECT_EQ(info.points_in_file, FileSize(path) / 16);
    EXPECT_EQ(cloud->size() + info.dropped_non_finite, FileSize(path) / 16);
    // First and last records straight from the bytes.
    std::ifstream in(path, std::ios::binary);
    float first[4], last[4];
    in.read(reinterpret_cast<char*>(first), 16);
    in.seekg(-16, std::ios::end);
    in.read(reinterpret_cast<char*>(last), 16);
    EXPECT_EQ(cloud->xyz.front(), Eigen::Vector3f(first[0], first[1], first[2]));
    EXPECT_EQ(cloud->intensity.front(), first[3]);
    EXPECT_EQ(cloud->xyz.back(), Eigen::Vector3f(last[0], last[1], last[2]));
    EXPECT_EQ(cloud->intensity.back(), last[3]);
  }
}

// ---- round trips ------------------------------------------------------------------------

class PcdRoundTrip : public ::testing::TestWithParam<std::tuple<PcdEncoding, bool>> {};

TEST_P(PcdRoundTrip, ExactAndReadableByPcl) {
  const auto [encoding, with_intensity] = GetParam();
  TempDir dir;
  const PointCloud cloud = RandomCloud(5000, with_intensity, 11);
  const std::string path = dir.File("cloud.pcd");
  const Status st = WritePcd(path, cloud, encoding);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_THAT(dir.Files(), ElementsAre("cloud.pcd"));
  PointCloudFileInfo info;
  auto back = ReadPointCloud(path, &info);
  ASSERT_TRUE(back.ok()) << back.message();
  const char* names[] = {"pcd-ascii", "pcd-binary", "pcd-binary_compressed"};
  EXPECT_EQ(info.format, names[static_cast<int>(encoding)]);
  ExpectSameCloud(cloud, *back);
  // PCL reads what we write.
  pcl::PointCloud<pcl::PointXYZI> ref;
  ASSERT_EQ(pcl::io::loadPCDFile(path, ref), 0);
  ASSERT_EQ(ref.size(), cloud.size());
  for (size_t k = 0; k < cloud.size(); k += 97) {
    EXPECT_EQ(ref[k].getVector3fMap(), cloud.xyz[k]);
    if (with_intensity) EXPECT_EQ(ref[k].intensity, cloud.intensity[k]);
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, PcdRoundTrip,
                         ::testing::Combine(::testing::Values(PcdEncoding::kAscii,
                                                              PcdEncoding::kBinary,
                                                              PcdEncoding::kBinaryCompressed),
                                            ::testing::Bool()));

TEST(PointCloudIo, ReadsPclWrittenFiles) {
  TempDir dir;
  const PointCloud cloud = RandomCloud(3000, true, 12);
  pcl::PointCloud<pcl::PointXYZI> pc;
  for (size_t k = 0; k < cloud.size(); ++k) {
    pcl::PointXYZI p;
    p.getVector3fMap() = cloud.xyz[k];
    p.intensity = cloud.intensity[k];
    pc.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir.File("a.pcd"), pc), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.File("b.pcd"), pc), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir.File("c.pcd"), pc), 0);
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"}) {
    auto back = ReadPointCloud(dir.File(name));
    ASSERT_TRUE(back.ok()) << back.message();
    if (std::string(name) == "a.pcd") {
      // PCL's ascii writer prints 8 significant digits: not always exact.
      ASSERT_EQ(back->size(), cloud.size());
      for (size_t k = 0; k < cloud.size(); ++k)
        ASSERT_LT((back->xyz[k] - cloud.xyz[k]).norm(), 1e-4f);
    } else {
      ExpectSameCloud(cloud, *back);
    }
  }
}

TEST(PointCloudIo, KittiBinRoundTripAndNoIntensity) {
  TempDir dir;
  const PointCloud cloud = RandomCloud(1000, true, 13);
  ASSERT_TRUE(WriteKittiBin(dir.File("a.bin"), cloud).ok());
  EXPECT_EQ(FileSize(dir.File("a.bin")), 16000u);
  auto back = ReadPointCloud(dir.File("a.bin"));
  ASSERT_TRUE(back.ok()) << back.message();
  ExpectSameCloud(cloud, *back);
  // Without intensity: written as 0.
  PointCloud xyz_only = RandomCloud(10, false, 14);
  ASSERT_TRUE(WriteKittiBin(dir.File("b.bin"), xyz_only).ok());
  back = ReadKittiBin(dir.File("b.bin"));
  ASSERT_TRUE(back.ok());
  ASSERT_EQ(back->size(), 10u);
  EXPECT_EQ(back->intensity[3], 0.0f);
  EXPECT_EQ(back->xyz[3], xyz_only.xyz[3]);
}

// ---- malformed input --------------------------------------------------------------------

std::string WriteBytes(const std::string& path, const std::vector<float>& floats, size_t extra) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(floats.data()), floats.size() * 4);
  for (size_t i = 0; i < extra; ++i) out.put('\0');
  return path;
}

TEST(PointCloudIo, KittiBinSizeNotMultipleOf16) {
  TempDir dir;
  const std::string path = WriteBytes(dir.File("cut.bin"), std::vector<float>(40, 1.0f), 7);
  auto cloud = ReadPointCloud(path);
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.message(), HasSubstr(path + ": size 167 bytes is not a multiple of 16"));
  EXPECT_THAT(cloud.message(), HasSubstr("7 bytes left after 10 points"));
}

TEST(PointCloudIo, TruncatedRealKittiBin) {
  TempDir dir;
  const std::string src = RealDataPath("kitti_object/velodyne/000001.bin");
  std::ifstream in(src, std::ios::binary);
  std::vector<char> bytes(1000 * 16 + 5);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::string path = dir.File("000001.bin");
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  auto cloud = ReadPointCloud(path);
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.message(), HasSubstr("size 16005 bytes is not a multiple of 16"));
}

TEST(PointCloudIo, EmptyFiles) {
  TempDir dir;
  for (const char* name : {"e.bin", "e.pcd", "e.ply"}) {
    const std::string path = WriteText(dir.File(name), "");
    auto cloud = ReadPointCloud(path);
    ASSERT_FALSE(cloud.ok()) << name;
    EXPECT_THAT(cloud.message(), HasSubstr(path + ": empty file"));
  }
}

TEST(PointCloudIo, NonFinitePointsAreDroppedAndCounted) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const std::string bin = WriteBytes(dir.File("nan.bin"),
                                     {1, 2, 3, 0.5f, nan, 0, 0, 1, 4, 5, 6, 0.25f, 7, inf, 8, 1,
                                      9, 9, 9, nan},
                                     0);
  PointCloudFileInfo info;
  auto cloud = ReadPointCloud(bin, &info);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  EXPECT_EQ(info.points_in_file, 5u);
  EXPECT_EQ(info.dropped_non_finite, 3u);
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_EQ(cloud->xyz[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(cloud->intensity[1], 0.25f);

  const std::string ascii = WriteText(dir.File("nan.pcd"),
                                      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                      "WIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n1 2 3\nnan nan nan\n4 5 6\n");
  cloud = ReadPointCloud(ascii, &info);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  EXPECT_EQ(info.dropped_non_finite, 1u);
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_FALSE(cloud->has_intensity());
}

struct BadPcd {
  const char* name;
  std::string text;
  const char* expected;
};

class PointCloudIoBad : public ::testing::TestWithParam<BadPcd> {};

TEST_P(PointCloudIoBad, FailsWithFileAndPlace) {
  const BadPcd& c = GetParam();
  TempDir dir;
  const std::string path = WriteText(dir.File(c.name), c.text);
  auto cloud = ReadPointCloud(path);
  ASSERT_FALSE(cloud.ok());
  EXPECT_THAT(cloud.message(), HasSubstr(path));
  EXPECT_THAT(cloud.message(), HasSubstr(c.expected));
}

const std::string kHeader4 =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
    "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

INSTANTIATE_TEST_SUITE_P(
    Malformed, PointCloudIoBad,
    ::testing::Values(
        BadPcd{"png.pcd", "\x89PNG\r\n\x1a\n\0\0\0\rIHDR", ":1: expected a PCD header"},
        BadPcd{"magic.ply", "plx\nformat ascii 1.0\n", ":1: expected the magic 'ply'"},
        BadPcd{"truncated_binary.pcd", kHeader4 + "DATA binary\n" + std::string(20, '\0'),
               "truncated: 2 points of 16 bytes need 32 bytes after the header (byte offset 149), found 20"},
        BadPcd{"ascii_short.pcd", kHeader4 + "DATA ascii\n1 2 3 4\n1 2 3\n", ":13: expected 4 values, found 3"},
        BadPcd{"ascii_word.pcd", kHeader4 + "DATA ascii\n1 2 3 4\n1 two 3 4\n",
               ":13: field y is 'two', expected a number"},
        BadPcd{"ascii_few.pcd", kHeader4 + "DATA ascii\n1 2 3 4\n", "announces 2 points, found 1"},
        BadPcd{"no_xyz.pcd",
               "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
               "POINTS 1\nDATA ascii\n1 2\n",
               "fields are a b; expected x, y and z"},
        BadPcd{"size_mismatch.pcd",
               "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
               "3 FIELDS but 2 SIZE"},
        BadPcd{"bad_type.pcd",
               "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
               "field 'z' has TYPE 'F' SIZE 3"},
        BadPcd{"no_data.pcd", "VERSION 0.7\nFIELDS x y z\n", "without a DATA line"},
        BadPcd{"bad_compressed.pcd",
               kHeader4 + "DATA binary_compressed\n" + std::string("\x05\0\0\0\x20\0\0\0abcde", 13),
               "corrupt binary_compressed data"},
        BadPcd{"wrong_uncompressed.pcd",
               kHeader4 + "DATA binary_compressed\n" + std::string("\x05\0\0\0\x10\0\0\0abcde", 13),
               "uncompressed size 16, expected 32"},
        // Found by fuzzing: without a newline after DATA the data would start past the end.
        BadPcd{"compressed_at_eof.pcd", kHeader4 + "DATA binary_compressed",
               "expected the 8-byte size prefix of binary_compressed data"},
        // 5 compressed bytes cannot become 1 MiB: refused before allocating it.
        BadPcd{"compressed_overclaim.pcd",
               "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
               "WIDTH 65536\nHEIGHT 1\nPOINTS 65536\nDATA binary_compressed\n" +
                   std::string("\x05\0\0\0\0\0\x10\0abcde", 13),
               "5 compressed bytes cannot hold 1048576"},
        BadPcd{"ply_no_vertex.ply", "ply\nformat ascii 1.0\nend_header\n", "no 'element vertex'"},
        BadPcd{"ply_truncated.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
               "property float y\nproperty float z\nend_header\n" + std::string(24, '\0'),
               ":3: truncated: the header's binary elements need at least 1200 bytes after the header "
               "(byte offset 117), found 24"},
        // Found by fuzzing: PCL sized its buffer from an ascii header's count (gigabytes) before
        // reading the body. ascii values take at least two bytes each (the last one, one).
        BadPcd{"ply_ascii_overclaim.ply",
               "ply\nformat ascii 1.0\nelement vertex 596523235\nproperty float x\nproperty float y\n"
               "property float z\nproperty float w\nend_header\n1 2 3 4\n",
               ":3: truncated: the header's ascii elements need at least 4772185879 bytes"},
        BadPcd{"ply_ascii_one_short.ply",
               "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
               "property float z\nend_header\n1 2 3\n4 5",
               "need at least 11 bytes after the header (byte offset 100), found 9"},
        // Every element counts, not only the vertices (PCL resizes range_grid from its count).
        BadPcd{"ply_range_grid_overclaim.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
               "property float y\nproperty float z\nelement range_grid 1000000000\n"
               "property list uchar int vertex_indices\nend_header\n" + std::string(13, '\0'),
               ":7: truncated: the header's binary elements need at least 1000000012 bytes"},
        BadPcd{"ply_empty_records.ply",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
               "property float z\nelement camera 9000000000000000000\nend_header\n1 2 3\n",
               ":7: truncated: the header's ascii elements need at least 9000000000000000005 bytes"},
        BadPcd{"ply_count_overflow.ply",
               "ply\nformat binary_big_endian 1.0\nelement vertex 9000000000000000000\nproperty double x\n"
               "property double y\nproperty double z\nend_header\n",
               "need at least 18446744073709551615 bytes"},
        BadPcd{"ply_bad_list.ply",
               "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
               "property float z\nelement face 1\nproperty list uchar vertex_indices\nend_header\n",
               ":8: expected 'property list COUNT_TYPE TYPE NAME'"},
        // Found by fuzzing: PCL's header parser asserted (abort) on an obj_info line whose
        // words were separated by vertical tabs, and would on an indented one.
        BadPcd{"ply_vertical_tab.ply",
               "ply\nformat ascii 1.0\n\x0b\x0bobj_info\x0b.59\nelement vertex 0\nend_header\n",
               ":3: control or non-ASCII character '\\x0b' in the header"},
        BadPcd{"ply_indented.ply", "ply\nformat ascii 1.0\n obj_info x\nelement vertex 0\nend_header\n",
               ":3: header line begins with white space"},
        BadPcd{"ply_unknown_keyword.ply", "ply\nformat ascii 1.0\nafoyartply\nelement vertex 0\nend_header\n",
               ":3: unknown header keyword 'afoyartply'"},
        BadPcd{"ply_property_first.ply", "ply\nformat ascii 1.0\nproperty float x\n",
               ":3: 'property' before any 'element'"},
        BadPcd{"unknown.xyz", "1 2 3\n", "unknown point cloud format"}),
    [](const ::testing::TestParamInfo<BadPcd>& info) {
      std::string n = info.param.name;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// ---- progress, cancel, memory -----------------------------------------------------------

class RecordingProgress : public Progress {
 public:
  explicit RecordingProgress(bool cancel) : cancel_(cancel) {}
  void Report(int64_t done, int64_t total, const std::string&) override {
    ++reports;
    last_done = done;
    last_total = total;
  }
  bool Cancelled() const override { return cancel_ && reports > 0; }
  int reports = 0;
  int64_t last_done = 0, last_total = 0;

 private:
  bool cancel_;
};

// A binary PCD of n points, x y z intensity, written in chunks (no cloud held in memory).
void WriteLargePcd(const std::string& path, size_t n) {
  std::ofstream out(path, std::ios::binary);
  out << "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH "
      << n << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA binary\n";
  std::vector<float> chunk(4 * 4096);
  for (size_t k = 0; k < n; k += 4096) {
    const size_t m = std::min<size_t>(4096, n - k);
    for (size_t j = 0; j < m; ++j) {
      const float v = static_cast<float>(k + j);
      chunk[4 * j] = v;
      chunk[4 * j + 1] = -v;
      chunk[4 * j + 2] = 0.5f * v;
      chunk[4 * j + 3] = 1.0f;
    }
    out.write(reinterpret_cast<const char*>(chunk.data()), static_cast<std::streamsize>(m * 16));
  }
}

TEST(PointCloudIo, ProgressAndCancel) {
  TempDir dir;
  const size_t n = 3'000'000;  // several read chunks
  WriteLargePcd(dir.File("big.pcd"), n);
  RecordingProgress progress(false);
  auto cloud = ReadPointCloud(dir.File("big.pcd"), nullptr, &progress);
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  EXPECT_EQ(cloud->size(), n);
  EXPECT_GT(progress.reports, 2);
  EXPECT_EQ(progress.last_done, static_cast<int64_t>(n));
  EXPECT_EQ(progress.last_total, static_cast<int64_t>(n));
  EXPECT_EQ(cloud->xyz[n - 1], Eigen::Vector3f(n - 1.f, -(n - 1.f), 0.5f * (n - 1.f)));

  RecordingProgress cancel(true);
  auto stopped = ReadPointCloud(dir.File("big.pcd"), nullptr, &cancel);
  ASSERT_FALSE(stopped.ok());
  EXPECT_THAT(stopped.message(), HasSubstr("big.pcd: cancelled"));
  EXPECT_EQ(cancel.reports, 1);
}

// A binary PCD must load in at most 1.5x the bytes of its points (16 a point): no second
// full copy as PCL's PCLPointCloud2 blob would make.
TEST(PointCloudIo, BinaryPcdPeakHeapIsCloseToThePointsOwnBytes) {
  TempDir dir;
  const size_t n = 2'000'000;
  WriteLargePcd(dir.File("big.pcd"), n);
  const int64_t before = g_heap_now.load();
  g_heap_peak.store(before);
  auto cloud = ReadPointCloud(dir.File("big.pcd"));
  ASSERT_TRUE(cloud.ok()) << cloud.message();
  const double own = 16.0 * n;
  const double peak = static_cast<double>(g_heap_peak.load() - before);
  std::printf("binary PCD of %zu points: peak heap %.1f MB for %.1f MB of points (%.3fx)\n", n,
              peak / 1e6, own / 1e6, peak / own);
  EXPECT_LE(peak, 1.5 * own);
  EXPECT_GE(peak, own);  // the accounting sees the cloud itself
}

TEST(PointCloudIo, WriterRefusesInconsistentCloudAndLeavesNoTemporary) {
  TempDir dir;
  PointCloud bad = RandomCloud(10, true, 15);
  bad.intensity.pop_back();
  const Status st = WritePcd(dir.File("bad.pcd"), bad);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("10 points but 9 intensities"));
  EXPECT_TRUE(dir.Files().empty());
}

}  // namespace
}  // namespace camloc::io
