// PLY files through PCL's reader. PCL sizes its buffers from the header's counts and
// asserts on some malformed header lines, so the header is read and checked here first; it
// also maps CloudCompare's "scalar_intensity" and the like to intensity.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/io/io_util.h"
#include "core/io/point_cloud_util.h"

namespace camloc::io::internal {
namespace {

namespace fs = std::filesystem;

struct PlyHeader {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  size_t vertices = 0;
  std::vector<std::string> vertex_properties;
  size_t data_offset = 0;    // first byte after end_header
  // The fewest bytes the body can take for the counts the header announces (every element,
  // not only the vertices): binary, the scalar sizes and list counts of each record; ascii,
  // one character and one separator a value. Saturates instead of overflowing.
  uint64_t min_body_bytes = 0;
  int max_element_line = 0;  // the line of the element that asks for the most bytes
};

// a * b and a + b, saturating at the largest uint64_t.
uint64_t SaturatingMul(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<uint64_t>::max() : r;
}
uint64_t SaturatingAdd(uint64_t a, uint64_t b) {
  uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<uint64_t>::max() : r;
}

int PlyTypeSize(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

Result<PlyHeader> ReadPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<PlyHeader>::Error(path + ": cannot open: " + std::strerror(errno));
  std::string raw;
  if (!std::getline(in, raw)) return Result<PlyHeader>::Error(path + ": empty file, expected a PLY header");
  if (internal::Trim(raw) != "ply")
    return Result<PlyHeader>::Error(path + ":1: expected the magic 'ply', found " + Quote(raw));
  PlyHeader h;
  bool in_vertex = false, have_vertex = false;
  int line_no = 1;
  size_t bytes = raw.size() + 1;
  // The element being read: its count, line, and the fewest bytes one of its records takes
  // in binary and in ascii.
  uint64_t count = 0, record_binary = 0, record_ascii = 0;
  int element_line = 0;
  uint64_t largest = 0;
  auto close_element = [&] {
    if (element_line == 0) return;
    // A record with no properties still counts as one byte: a header must not announce
    // billions of empty records that would be looped over.
    const uint64_t record = std::max<uint64_t>(1, h.format == "ascii" ? record_ascii : record_binary);
    const uint64_t need = SaturatingMul(count, record);
    h.min_body_bytes = SaturatingAdd(h.min_body_bytes, need);
    if (need >= largest) {
      largest = need;
      h.max_element_line = element_line;
    }
  };
  while (std::getline(in, raw)) {
    ++line_no;
    bytes += raw.size() + 1;
    if (bytes > kMaxHeaderBytes) break;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    // PCL's header parser splits some lines on spaces only and asserts on what it then
    // finds (an obj_info line indented or separated by a vertical tab aborts the process),
    // so a header line must begin with its keyword and hold printable characters and tabs.
    if (!raw.empty() && raw.back() == '\r') raw.pop_back();
    if (!raw.empty() && (raw[0] == ' ' || raw[0] == '\t'))
      return Result<PlyHeader>::Error(where + "header line begins with white space; expected a keyword first");
    for (const char ch : raw)
      if ((static_cast<unsigned char>(ch) < 0x20 && ch != '\t') || static_cast<unsigned char>(ch) >= 0x7f)
        return Result<PlyHeader>::Error(where + "control or non-ASCII character " + Quote(std::string(1, ch)) +
                                        " in the header");
    const auto tok = internal::Split(raw, " \t");
    if (tok.empty()) continue;
    if (tok[0] != "format" && tok[0] != "element" && tok[0] != "property" && tok[0] != "comment" &&
        tok[0] != "obj_info" && tok[0] != "end_header")
      return Result<PlyHeader>::Error(where + "unknown header keyword " + Quote(tok[0]) +
                                      " (expected format, element, property, comment, obj_info or end_header)");
    if (tok[0] == "end_header") {
      h.data_offset = bytes;
      if (h.format.empty()) return Result<PlyHeader>::Error(path + ": no 'format' line in the header");
      if (!have_vertex) return Result<PlyHeader>::Error(path + ": no 'element vertex' in the header");
      close_element();
      // ascii: the last value needs no separator after it.
      if (h.format == "ascii" && h.min_body_bytes > 0) --h.min_body_bytes;
      return h;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2 || (tok[1] != "ascii" && tok[1] != "binary_little_endian" &&
                             tok[1] != "binary_big_endian"))
        return Result<PlyHeader>::Error(where + "expected format ascii|binary_little_endian|binary_big_endian");
      if (element_line != 0) return Result<PlyHeader>::Error(where + "'format' after the first element");
      h.format = std::string(tok[1]);
    } else if (tok[0] == "element") {
      close_element();
      if (tok.size() != 3) return Result<PlyHeader>::Error(where + "expected 'element NAME COUNT'");
      int64_t n;
      if (!internal::ParseInt64(tok[2], &n) || n < 0)
        return Result<PlyHeader>::Error(where + "element " + std::string(tok[1]) + " count " + Quote(tok[2]) +
                                        ", expected a non-negative integer");
      in_vertex = tok[1] == "vertex";
      if (in_vertex) {
        if (have_vertex) return Result<PlyHeader>::Error(where + "a second 'element vertex'");
        h.vertices = static_cast<size_t>(n);
        have_vertex = true;
      }
      count = static_cast<uint64_t>(n);
      record_binary = record_ascii = 0;
      element_line = line_no;
    } else if (tok[0] == "property") {
      if (element_line == 0) return Result<PlyHeader>::Error(where + "'property' before any 'element'");
      if (tok.size() >= 2 && tok[1] == "list") {
        if (in_vertex)
          return Result<PlyHeader>::Error(where + "list property in the vertex element; expected scalars");
        if (tok.size() != 5) return Result<PlyHeader>::Error(where + "expected 'property list COUNT_TYPE TYPE NAME'");
        const int count_size = PlyTypeSize(tok[2]);
        if (count_size == 0 || PlyTypeSize(tok[3]) == 0)
          return Result<PlyHeader>::Error(where + "unknown list type in " + Quote(raw));
        record_binary += count_size;  // an empty list still has its count
        record_ascii += 2;
        continue;
      }
      if (tok.size() != 3) return Result<PlyHeader>::Error(where + "expected 'property TYPE NAME'");
      const int size = PlyTypeSize(tok[1]);
      if (size == 0) return Result<PlyHeader>::Error(where + "unknown property type " + Quote(tok[1]));
      record_binary += size;
      record_ascii += 2;
      if (in_vertex) h.vertex_properties.emplace_back(tok[2]);
    }
  }
  return Result<PlyHeader>::Error(path + ": the PLY header has no end_header line");
}

bool FieldType(const pcl::PCLPointField& f, char* type, int* size) {
  using F = pcl::PCLPointField;
  switch (f.datatype) {
    case F::INT8: *type = 'I'; *size = 1; return true;
    case F::UINT8: *type = 'U'; *size = 1; return true;
    case F::INT16: *type = 'I'; *size = 2; return true;
    case F::UINT16: *type = 'U'; *size = 2; return true;
    case F::INT32: *type = 'I'; *size = 4; return true;
    case F::UINT32: *type = 'U'; *size = 4; return true;
    case F::FLOAT32: *type = 'F'; *size = 4; return true;
    case F::FLOAT64: *type = 'F'; *size = 8; return true;
    default: return false;
  }
}

}  // namespace

Result<PointCloud> ReadPly(const std::string& path, PointCloudFileInfo* info, Progress* progress) {
  auto header = ReadPlyHeader(path);
  CAMLOC_RETURN_IF_ERROR(header);
  {
    std::vector<Field> props;
    for (const auto& n : header->vertex_properties) props.push_back(Field{n});
    if (!FindLayout(props).has_xyz())
      return Result<PointCloud>::Error(path + ": vertex properties lack x, y or z");
  }
  {
    // PCL sizes its buffers from the header's counts before it reads a byte of the body, so
    // a header that announces more than the file can hold is refused here (it would
    // otherwise ask for gigabytes).
    std::error_code ec;
    const uintmax_t size = fs::file_size(path, ec);
    const uint64_t have = !ec && size > header->data_offset ? size - header->data_offset : 0;
    if (have < header->min_body_bytes)
      return Result<PointCloud>::Error(
          path + ":" + std::to_string(header->max_element_line) + ": truncated: the header's " +
          (header->format == "ascii" ? "ascii" : "binary") + " elements need at least " +
          std::to_string(header->min_body_bytes) + " bytes after the header (byte offset " +
          std::to_string(header->data_offset) + "), found " + std::to_string(have) + " (" +
          std::to_string(header->vertices) + " vertices of " + std::to_string(header->vertex_properties.size()) +
          " properties)");
  }
  pcl::PCLPointCloud2 blob;
  try {
    pcl::PLYReader reader;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0;
    if (reader.read(path, blob, origin, orientation, version, 0) < 0)
      return Result<PointCloud>::Error(path + ": PCL's PLY reader failed (truncated or malformed "
                                       "PLY body after a valid header)");
  } catch (const std::exception& e) {
    return Result<PointCloud>::Error(path + ": PLY: " + e.what());
  }
  const size_t n = static_cast<size_t>(blob.width) * blob.height;
  if (n != header->vertices)
    return Result<PointCloud>::Error(path + ": the header announces " + std::to_string(header->vertices) +
                                     " vertices, PCL read " + std::to_string(n));
  std::vector<Field> fields;
  for (const auto& f : blob.fields) {
    Field fd;
    fd.name = f.name;
    fd.offset = f.offset;
    fd.count = static_cast<int>(f.count);
    if (!FieldType(f, &fd.type, &fd.size)) continue;
    fields.push_back(fd);
  }
  Converter conv{&fields, FindLayout(fields), false};
  if (!conv.layout.has_xyz())
    return Result<PointCloud>::Error(path + ": PCL read no x, y, z fields");
  conv.with_intensity = conv.layout.intensity >= 0;
  PointCloud cloud;
  cloud.reserve(n, conv.with_intensity);
  size_t dropped = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!conv.Add(&cloud, blob.data.data() + k * blob.point_step)) ++dropped;
    if (progress && (k + 1) % (1 << 20) == 0) {
      progress->Report(static_cast<int64_t>(k + 1), static_cast<int64_t>(n), "reading " + path);
      if (progress->Cancelled()) return Cancelled(path);
    }
  }
  if (info) {
    info->format = "ply";
    if (header->format != "binary_little_endian") info->format += "-" + header->format;
    info->fields = header->vertex_properties;
    info->points_in_file = n;
    info->dropped_non_finite = dropped;
  }
  return cloud;
}

}  // namespace camloc::io::internal
