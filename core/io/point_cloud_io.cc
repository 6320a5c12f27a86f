// PCD ascii and binary are parsed here, straight into PointCloud: PCL's reader first builds a
// PCLPointCloud2 blob (a second full copy), which a 50 M-point map cannot afford. PCD
// binary_compressed is decompressed with PCL's LZF (one buffer of the uncompressed size is
// needed for that); PLY goes through PCL's reader (ply_io.cc).
#include "core/io/point_cloud_io.h"

#include <pcl/io/lzf.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/io/io_util.h"
#include "core/io/point_cloud_util.h"

namespace camloc::io {
using internal::AddPoint;
using internal::CheckCloud;
using internal::Cancelled;
using internal::Converter;
using internal::Field;
using internal::FindLayout;
using internal::kChunkBytes;
using internal::kMaxHeaderBytes;
using internal::Layout;
using internal::ReadPly;
using internal::ReadScalar;
namespace {

namespace fs = std::filesystem;
using internal::Quote;


bool ValidType(char type, int size) {
  if (type == 'F') return size == 4 || size == 8;
  if (type == 'I' || type == 'U') return size == 1 || size == 2 || size == 4 || size == 8;
  return false;
}

std::vector<std::string> FieldNames(const std::vector<Field>& fields) {
  std::vector<std::string> names;
  for (const auto& f : fields) names.push_back(f.name);
  return names;
}

// ---- PCD --------------------------------------------------------------------------------

struct PcdHeader {
  std::vector<Field> fields;
  size_t point_step = 0;
  size_t width = 0, height = 1, points = 0;
  std::string data;        // ascii, binary, binary_compressed
  size_t data_offset = 0;  // byte offset of the first data byte
  int data_line = 0;       // line number of DATA
};

Result<PcdHeader> ReadPcdHeader(const std::string& path, std::istream& in) {
  PcdHeader h;
  std::vector<std::string> names, types;
  std::vector<int> sizes, counts;
  bool have_points = false, have_width = false;
  std::string raw;
  int line_no = 0;
  size_t offset = 0;
  while (true) {
    if (!std::getline(in, raw)) {
      if (line_no == 0) return Result<PcdHeader>::Error(path + ": empty file, expected a PCD header");
      return Result<PcdHeader>::Error(path + ": the header ends at line " + std::to_string(line_no) +
                                      " without a DATA line; expected DATA ascii|binary|binary_compressed");
    }
    ++line_no;
    offset += raw.size() + (in.eof() ? 0 : 1);  // the last line may lack its newline
    if (offset > kMaxHeaderBytes)
      return Result<PcdHeader>::Error(path + ": no DATA line in the first " +
                                      std::to_string(kMaxHeaderBytes) + " bytes; not a PCD file");
    const std::string_view line = internal::Trim(raw);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (line.empty() || line.front() == '#') continue;
    const auto tok = internal::Split(line, " \t");
    const std::string key(tok[0]);
    auto ints = [&](std::vector<int>* out) -> Status {
      for (size_t i = 1; i < tok.size(); ++i) {
        int64_t v;
        if (!internal::ParseInt64(tok[i], &v) || v <= 0 || v > (1 << 20))
          return Status::Error(where + key + " value " + Quote(tok[i]) + ", expected a positive integer");
        out->push_back(static_cast<int>(v));
      }
      return Status::Ok();
    };
    auto one_count = [&](size_t* out) -> Status {
      int64_t v;
      if (tok.size() != 2 || !internal::ParseInt64(tok[1], &v) || v < 0)
        return Status::Error(where + key + ": expected one non-negative integer");
      *out = static_cast<size_t>(v);
      return Status::Ok();
    };
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (size_t i = 1; i < tok.size(); ++i) names.emplace_back(tok[i]);
    } else if (key == "SIZE") {
      CAMLOC_RETURN_IF_ERROR(ints(&sizes));
    } else if (key == "TYPE") {
      for (size_t i = 1; i < tok.size(); ++i) types.emplace_back(tok[i]);
    } else if (key == "COUNT") {
      CAMLOC_RETURN_IF_ERROR(ints(&counts));
    } else if (key == "WIDTH") {
      CAMLOC_RETURN_IF_ERROR(one_count(&h.width));
      have_width = true;
    } else if (key == "HEIGHT") {
      CAMLOC_RETURN_IF_ERROR(one_count(&h.height));
    } else if (key == "POINTS") {
      CAMLOC_RETURN_IF_ERROR(one_count(&h.points));
      have_points = true;
    } else if (key == "VIEWPOINT") {
      continue;
    } else if (key == "DATA") {
      if (tok.size() != 2 || (tok[1] != "ascii" && tok[1] != "binary" && tok[1] != "binary_compressed"))
        return Result<PcdHeader>::Error(where + "expected DATA ascii, binary or binary_compressed");
      h.data = std::string(tok[1]);
      h.data_offset = offset;
      h.data_line = line_no;
      break;
    } else {
      if (names.empty() && line_no <= 2)
        return Result<PcdHeader>::Error(where + "expected a PCD header (VERSION, FIELDS, ...), found " +
                                        Quote(line) + "; not a PCD file");
      return Result<PcdHeader>::Error(where + "unknown PCD header key " + Quote(key));
    }
  }
  const std::string where = path + ": header: ";
  if (names.empty()) return Result<PcdHeader>::Error(where + "no FIELDS line");
  if (counts.empty()) counts.assign(names.size(), 1);
  if (sizes.size() != names.size() || types.size() != names.size() || counts.size() != names.size())
    return Result<PcdHeader>::Error(where + std::to_string(names.size()) + " FIELDS but " +
                                    std::to_string(sizes.size()) + " SIZE, " +
                                    std::to_string(types.size()) + " TYPE and " +
                                    std::to_string(counts.size()) + " COUNT values; expected as many");
  for (size_t i = 0; i < names.size(); ++i) {
    Field f;
    f.name = names[i];
    f.size = sizes[i];
    f.type = types[i].size() == 1 ? types[i][0] : '?';
    f.count = counts[i];
    if (!ValidType(f.type, f.size))
      return Result<PcdHeader>::Error(where + "field " + Quote(f.name) + " has TYPE " + Quote(types[i]) +
                                      " SIZE " + std::to_string(f.size) +
                                      "; expected F 4|8, I 1|2|4|8 or U 1|2|4|8");
    f.offset = h.point_step;
    h.point_step += static_cast<size_t>(f.size) * f.count;
    h.fields.push_back(f);
  }
  if (!have_points) {
    if (!have_width) return Result<PcdHeader>::Error(where + "neither POINTS nor WIDTH given");
    h.points = h.width * h.height;
  }
  if (have_width && h.width * h.height != h.points)
    return Result<PcdHeader>::Error(where + "WIDTH x HEIGHT = " + std::to_string(h.width * h.height) +
                                    " but POINTS = " + std::to_string(h.points));
  const Layout l = FindLayout(h.fields);
  if (!l.has_xyz())
    return Result<PcdHeader>::Error(where + "fields are " + [&] {
      std::string s;
      for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
      return s;
    }() + "; expected x, y and z");
  for (int i : {l.x, l.y, l.z})
    if (h.fields[i].count != 1)
      return Result<PcdHeader>::Error(where + "field " + h.fields[i].name + " has COUNT " +
                                      std::to_string(h.fields[i].count) + ", expected 1");
  return h;
}

Status ReadPcdBinary(const std::string& path, std::istream& in, const PcdHeader& h,
                     size_t file_size, const Converter& conv, PointCloud* cloud,
                     size_t* dropped, Progress* progress) {
  const size_t have = file_size > h.data_offset ? file_size - h.data_offset : 0;
  const size_t need = h.points * h.point_step;
  if (h.point_step > 0 && h.points > have / h.point_step)
    return Status::Error(path + ": truncated: " + std::to_string(h.points) + " points of " +
                         std::to_string(h.point_step) + " bytes need " + std::to_string(need) +
                         " bytes after the header (byte offset " + std::to_string(h.data_offset) +
                         "), found " + std::to_string(have));
  const size_t per_chunk = std::max<size_t>(1, kChunkBytes / std::max<size_t>(1, h.point_step));
  std::vector<uint8_t> buf(std::min(h.points, per_chunk) * h.point_step);
  size_t done = 0;
  while (done < h.points) {
    const size_t n = std::min(per_chunk, h.points - done);
    in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(n * h.point_step));
    if (static_cast<size_t>(in.gcount()) != n * h.point_step)
      return Status::Error(path + ": read error at byte offset " +
                           std::to_string(h.data_offset + done * h.point_step));
    for (size_t k = 0; k < n; ++k)
      if (!conv.Add(cloud, buf.data() + k * h.point_step)) ++*dropped;
    done += n;
    if (progress) {
      progress->Report(static_cast<int64_t>(done), static_cast<int64_t>(h.points), "reading " + path);
      if (progress->Cancelled()) return Cancelled(path);
    }
  }
  return Status::Ok();
}

Status ReadPcdAscii(const std::string& path, std::istream& in, const PcdHeader& h,
                    const Converter& conv, PointCloud* cloud, size_t* dropped, Progress* progress) {
  size_t values_per_point = 0;
  for (const auto& f : h.fields) values_per_point += f.count;
  // Index of each field's first value in a line.
  std::vector<size_t> first(h.fields.size());
  for (size_t i = 0, k = 0; i < h.fields.size(); k += h.fields[i].count, ++i) first[i] = k;
  const Layout& l = conv.layout;
  std::string raw;
  int line_no = h.data_line;
  size_t done = 0;
  while (done < h.points) {
    if (!std::getline(in, raw))
      return Status::Error(path + ": truncated: the header announces " + std::to_string(h.points) +
                           " points, found " + std::to_string(done) + " (end of file after line " +
                           std::to_string(line_no) + ")");
    ++line_no;
    const std::string_view line = internal::Trim(raw);
    if (line.empty()) continue;
    const auto tok = internal::Split(line, " \t");
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (tok.size() != values_per_point)
      return Status::Error(where + "expected " + std::to_string(values_per_point) + " values, found " +
                           std::to_string(tok.size()));
    double v[4] = {0, 0, 0, 0};
    const int idx[4] = {l.x, l.y, l.z, conv.with_intensity ? l.intensity : -1};
    for (int j = 0; j < 4; ++j) {
      if (idx[j] < 0) continue;
      const std::string_view t = tok[first[idx[j]]];
      if (!internal::ParseDouble(t, &v[j]))
        return Status::Error(where + "field " + h.fields[idx[j]].name + " is " + Quote(t) +
                             ", expected a number");
    }
    if (!AddPoint(cloud, v[0], v[1], v[2], v[3], conv.with_intensity)) ++*dropped;
    ++done;
    if (progress && done % 65536 == 0) {
      progress->Report(static_cast<int64_t>(done), static_cast<int64_t>(h.points), "reading " + path);
      if (progress->Cancelled()) return Cancelled(path);
    }
  }
  return Status::Ok();
}

// binary_compressed: uint32 compressed size, uint32 uncompressed size, LZF data whose
// uncompressed form stores the fields one after another (all x, then all y, ...).
Status ReadPcdCompressed(const std::string& path, std::istream& in, const PcdHeader& h,
                         size_t file_size, const Converter& conv, PointCloud* cloud,
                         size_t* dropped, Progress* progress) {
  const size_t have = file_size > h.data_offset ? file_size - h.data_offset : 0;
  if (have < 8)
    return Status::Error(path + ": truncated: expected the 8-byte size prefix of binary_compressed "
                         "data at byte offset " + std::to_string(h.data_offset));
  uint32_t sizes[2];
  in.read(reinterpret_cast<char*>(sizes), 8);
  const size_t comp = sizes[0], uncomp = sizes[1];
  const size_t need = h.points * h.point_step;
  if (uncomp != need)
    return Status::Error(path + ": byte offset " + std::to_string(h.data_offset + 4) +
                         ": uncompressed size " + std::to_string(uncomp) + ", expected " +
                         std::to_string(need) + " (" + std::to_string(h.points) + " points of " +
                         std::to_string(h.point_step) + " bytes)");
  if (have - 8 < comp)
    return Status::Error(path + ": truncated: " + std::to_string(comp) +
                         " bytes of compressed data announced at byte offset " +
                         std::to_string(h.data_offset) + ", found " + std::to_string(have - 8));
  // LZF expands at most about 90x (a 3-byte back reference copies up to 264 bytes), so a
  // larger claim is corrupt; checked before the uncompressed buffer is allocated.
  constexpr size_t kMaxLzfRatio = 100;
  if (uncomp > comp * kMaxLzfRatio + 1024)
    return Status::Error(path + ": corrupt binary_compressed data at byte offset " + std::to_string(h.data_offset) +
                         ": " + std::to_string(comp) + " compressed bytes cannot hold " + std::to_string(uncomp) +
                         " (LZF expands at most ~90x)");
  if (h.points == 0) return Status::Ok();
  std::vector<uint8_t> packed(comp);
  in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(comp));
  if (static_cast<size_t>(in.gcount()) != comp)
    return Status::Error(path + ": read error at byte offset " + std::to_string(h.data_offset + 8));
  std::vector<uint8_t> data(uncomp);
  const unsigned got = pcl::lzfDecompress(packed.data(), static_cast<unsigned>(comp), data.data(),
                                          static_cast<unsigned>(uncomp));
  if (got != uncomp)
    return Status::Error(path + ": corrupt binary_compressed data at byte offset " +
                         std::to_string(h.data_offset + 8) + " (LZF decompression gave " +
                         std::to_string(got) + " of " + std::to_string(uncomp) + " bytes)");
  std::vector<uint8_t>().swap(packed);
  // Start of each field's block.
  std::vector<size_t> block(h.fields.size());
  for (size_t i = 0, off = 0; i < h.fields.size(); ++i) {
    block[i] = off;
    off += h.points * h.fields[i].size * h.fields[i].count;
  }
  const Layout& l = conv.layout;
  auto value = [&](int f, size_t k) {
    const Field& fd = h.fields[f];
    return ReadScalar(data.data() + block[f] + k * fd.size * fd.count, fd.type, fd.size);
  };
  for (size_t k = 0; k < h.points; ++k) {
    const double i = conv.with_intensity ? value(l.intensity, k) : 0.0;
    if (!AddPoint(cloud, value(l.x, k), value(l.y, k), value(l.z, k), i, conv.with_intensity))
      ++*dropped;
    if (progress && (k + 1) % (1 << 20) == 0) {
      progress->Report(static_cast<int64_t>(k + 1), static_cast<int64_t>(h.points), "reading " + path);
      if (progress->Cancelled()) return Cancelled(path);
    }
  }
  return Status::Ok();
}

Result<PointCloud> ReadPcd(const std::string& path, PointCloudFileInfo* info, Progress* progress) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<PointCloud>::Error(path + ": cannot open: " + std::strerror(errno));
  std::error_code ec;
  const size_t file_size = fs::file_size(path, ec);
  auto h = ReadPcdHeader(path, in);
  CAMLOC_RETURN_IF_ERROR(h);
  // getline may have read past a header line ending in "\r\n"; re-seek to be exact.
  in.clear();
  in.seekg(static_cast<std::streamoff>(h->data_offset));
  Converter conv{&h->fields, FindLayout(h->fields), false};
  conv.with_intensity = conv.layout.intensity >= 0 && h->fields[conv.layout.intensity].count == 1;
  PointCloud cloud;
  // Reserve no more than the file can hold, so a header that announces billions of points
  // gives a "truncated" error below instead of an allocation failure.
  const size_t payload = file_size > h->data_offset ? file_size - h->data_offset : 0;
  const size_t step = std::max<size_t>(1, h->point_step);
  const size_t most = h->data == "binary" ? payload / step
              : h->data == "ascii"  ? payload / 2
                                    : payload / step * 100;  // LZF expands at most ~90x
  cloud.reserve(std::min(h->points, most), conv.with_intensity);
  size_t dropped = 0;
  Status st;
  if (h->data == "binary")
    st = ReadPcdBinary(path, in, *h, file_size, conv, &cloud, &dropped, progress);
  else if (h->data == "ascii")
    st = ReadPcdAscii(path, in, *h, conv, &cloud, &dropped, progress);
  else
    st = ReadPcdCompressed(path, in, *h, file_size, conv, &cloud, &dropped, progress);
  CAMLOC_RETURN_IF_ERROR(st);
  if (info) {
    info->format = "pcd-" + h->data;
    info->fields = FieldNames(h->fields);
    info->points_in_file = h->points;
    info->dropped_non_finite = dropped;
  }
  if (progress) progress->Report(static_cast<int64_t>(h->points), static_cast<int64_t>(h->points), "reading " + path);
  return cloud;
}

// ---- writing ----------------------------------------------------------------------------

std::string PcdHeaderText(const PointCloud& cloud, const char* data) {
  const bool inten = cloud.has_intensity();
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    << "FIELDS x y z" << (inten ? " intensity" : "") << "\n"
    << "SIZE 4 4 4" << (inten ? " 4" : "") << "\n"
    << "TYPE F F F" << (inten ? " F" : "") << "\n"
    << "COUNT 1 1 1" << (inten ? " 1" : "") << "\n"
    << "WIDTH " << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
    << "POINTS " << cloud.size() << "\nDATA " << data << "\n";
  return h.str();
}


}  // namespace

Result<PointCloud> ReadPointCloud(const std::string& path, PointCloudFileInfo* info,
                                  Progress* progress) {
  const std::string ext = internal::Extension(path);
  if (ext == ".bin") return ReadKittiBin(path, info);
  if (ext == ".pcd") return ReadPcd(path, info, progress);
  if (ext == ".ply") return ReadPly(path, info, progress);
  // No telling extension: look at the first bytes.
  std::ifstream in(path, std::ios::binary);
  if (!in) return Result<PointCloud>::Error(path + ": cannot open: " + std::strerror(errno));
  char head[16] = {};
  in.read(head, sizeof head);
  const std::string_view h(head, static_cast<size_t>(in.gcount()));
  if (h.substr(0, 4) == "ply\n" || h.substr(0, 5) == "ply\r\n") return ReadPly(path, info, progress);
  if (h.substr(0, 1) == "#" || h.substr(0, 7) == "VERSION" || h.substr(0, 6) == "FIELDS")
    return ReadPcd(path, info, progress);
  return Result<PointCloud>::Error(path + ": unknown point cloud format (expected .pcd, .ply or "
                                   "KITTI .bin)");
}

Status WritePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  CAMLOC_RETURN_IF_ERROR(CheckCloud(path, cloud));
  const bool inten = cloud.has_intensity();
  const size_t n = cloud.size();
  return internal::WriteFileAtomic(
      path,
      [&](std::ostream& out) -> Status {
        if (encoding == PcdEncoding::kAscii) {
          out << PcdHeaderText(cloud, "ascii");
          char line[128];
          for (size_t k = 0; k < n; ++k) {
            const auto& p = cloud.xyz[k];
            // 9 significant digits round-trip a float exactly.
            int len = std::snprintf(line, sizeof line, "%.9g %.9g %.9g", p.x(), p.y(), p.z());
            if (inten) len += std::snprintf(line + len, sizeof line - len, " %.9g", cloud.intensity[k]);
            line[len++] = '\n';
            out.write(line, len);
          }
          return Status::Ok();
        }
        const size_t step = inten ? 16 : 12;
        if (encoding == PcdEncoding::kBinary) {
          out << PcdHeaderText(cloud, "binary");
          std::vector<float> buf;
          const size_t chunk = 1 << 16;
          for (size_t b = 0; b < n; b += chunk) {
            const size_t e = std::min(n, b + chunk);
            buf.clear();
            for (size_t k = b; k < e; ++k) {
              buf.insert(buf.end(), cloud.xyz[k].data(), cloud.xyz[k].data() + 3);
              if (inten) buf.push_back(cloud.intensity[k]);
            }
            out.write(reinterpret_cast<const char*>(buf.data()),
                      static_cast<std::streamsize>(buf.size() * sizeof(float)));
          }
          return Status::Ok();
        }
        // binary_compressed: fields one after another, LZF-compressed as one block.
        const size_t raw_bytes = n * step;
        if (raw_bytes > std::numeric_limits<uint32_t>::max() / 2)
          return Status::Error(path + ": " + std::to_string(n) +
                               " points are too many for binary_compressed (4 GiB limit); use binary");
        std::vector<float> soa(n * (inten ? 4 : 3));
        for (size_t k = 0; k < n; ++k) {
          soa[k] = cloud.xyz[k].x();
          soa[n + k] = cloud.xyz[k].y();
          soa[2 * n + k] = cloud.xyz[k].z();
          if (inten) soa[3 * n + k] = cloud.intensity[k];
        }
        std::vector<char> packed(raw_bytes * 3 / 2 + 8);
        uint32_t comp = 0;
        if (raw_bytes > 0) {
          comp = pcl::lzfCompress(soa.data(), static_cast<unsigned>(raw_bytes), packed.data(),
                                  static_cast<unsigned>(packed.size()));
          if (comp == 0) return Status::Error(path + ": LZF compression failed");
        }
        const uint32_t sizes[2] = {comp, static_cast<uint32_t>(raw_bytes)};
        out << PcdHeaderText(cloud, "binary_compressed");
        out.write(reinterpret_cast<const char*>(sizes), 8);
        out.write(packed.data(), comp);
        return Status::Ok();
      },
      /*binary=*/true);
}

}  // namespace camloc::io
