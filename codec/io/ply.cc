#include "codec/io/ply.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "codec/core/file_io.h"
#include "codec/io/obj_sequence.h"

namespace famc {
namespace {

enum class PlyFormat { kAscii, kLittle, kBig };

// Scalar type sizes by PLY name (0 = unknown).
int TypeSize(std::string_view t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}
bool IsSigned(std::string_view t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}
bool IsFloat(std::string_view t) { return t == "float" || t == "float32" || t == "double" || t == "float64"; }

struct Property {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // "" = scalar
};
struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> w;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) w.push_back(line.substr(i, j - i));
    i = j;
  }
  return w;
}

// Reads the body value by value.
class Body {
 public:
  Body(std::span<const uint8_t> bytes, size_t pos, PlyFormat format, const std::string& name, int line)
      : b_(bytes), pos_(pos), format_(format), name_(name), line_(line) {}

  size_t left() const { return b_.size() - pos_; }
  int line() const { return line_; }

  Status Value(const std::string& type, double* out) {
    if (format_ == PlyFormat::kAscii) return Ascii(out);
    const int size = TypeSize(type);
    if (left() < static_cast<size_t>(size)) return CorruptStreamError(name_ + ": PLY body ends early (truncated file)");
    uint8_t raw[8];
    std::memcpy(raw, b_.data() + pos_, static_cast<size_t>(size));
    pos_ += static_cast<size_t>(size);
    if (format_ == PlyFormat::kBig) std::reverse(raw, raw + size);
    if (IsFloat(type)) {
      if (size == 4) {
        float f;
        std::memcpy(&f, raw, 4);
        *out = f;
      } else {
        std::memcpy(out, raw, 8);
      }
      return Status::Ok();
    }
    uint64_t u = 0;
    std::memcpy(&u, raw, static_cast<size_t>(size));  // little-endian host
    if (IsSigned(type)) {
      const int shift = 64 - 8 * size;
      *out = static_cast<double>(static_cast<int64_t>(u << shift) >> shift);
    } else {
      *out = static_cast<double>(u);
    }
    return Status::Ok();
  }

 private:
  Status Ascii(double* out) {
    while (pos_ < b_.size() && std::isspace(b_[pos_])) {
      if (b_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const char* p = reinterpret_cast<const char*>(b_.data()) + pos_;
    const char* e = reinterpret_cast<const char*>(b_.data()) + b_.size();
    if (p == e) return CorruptStreamError(name_ + ": line " + std::to_string(line_) + ": PLY body ends early");
    const auto r = std::from_chars(p, e, *out);
    if (r.ec != std::errc() || (r.ptr != e && !std::isspace(static_cast<unsigned char>(*r.ptr))))
      return CorruptStreamError(name_ + ": line " + std::to_string(line_) + ": not a number");
    pos_ += static_cast<size_t>(r.ptr - p);
    return Status::Ok();
  }

  std::span<const uint8_t> b_;
  size_t pos_;
  PlyFormat format_;
  const std::string& name_;
  int line_;
};

}  // namespace

Status ParsePly(std::span<const uint8_t> bytes, const std::string& name, PlyMesh* mesh) {
  mesh->positions.clear();
  mesh->triangles.clear();
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (text.substr(0, 4) != "ply\n" && text.substr(0, 5) != "ply\r\n")
    return CorruptStreamError(name + ": not a PLY file: it does not start with \"ply\"");
  size_t pos = 0;
  int line = 0;
  std::vector<Element> elements;
  bool have_format = false, ended = false;
  PlyFormat format = PlyFormat::kAscii;
  while (pos < text.size() && !ended) {
    const size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) break;
    const std::string_view l = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    const auto w = Words(l);
    const std::string where = name + ": line " + std::to_string(line) + ": ";
    if (w.empty() || w[0] == "ply" || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
    } else if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") return CorruptStreamError(where + "bad format line");
      if (w[1] == "ascii")
        format = PlyFormat::kAscii;
      else if (w[1] == "binary_little_endian")
        format = PlyFormat::kLittle;
      else if (w[1] == "binary_big_endian")
        format = PlyFormat::kBig;
      else
        return CorruptStreamError(where + "unknown format '" + std::string(w[1]) + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) return CorruptStreamError(where + "bad element line");
      Element e;
      e.name = w[1];
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size())
        return CorruptStreamError(where + "bad element count '" + std::string(w[2]) + "'");
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (elements.empty()) return CorruptStreamError(where + "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.count_type = w[2], p.type = w[3], p.name = w[4];
        if (TypeSize(p.count_type) == 0 || IsFloat(p.count_type))
          return CorruptStreamError(where + "bad list count type '" + p.count_type + "'");
      } else if (w.size() == 3) {
        p.type = w[1], p.name = w[2];
      } else {
        return CorruptStreamError(where + "bad property line");
      }
      if (TypeSize(p.type) == 0) return CorruptStreamError(where + "unknown property type '" + p.type + "'");
      elements.back().properties.push_back(std::move(p));
    } else {
      return CorruptStreamError(where + "unknown header keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!ended) return CorruptStreamError(name + ": PLY header has no end_header line");
  if (!have_format) return CorruptStreamError(name + ": PLY header has no format line");

  Body body(bytes, pos, format, name, line + 1);
  bool have_vertices = false;
  uint64_t num_vertices = 0;
  for (const Element& e : elements) {
    // Smallest record: the fixed sizes (binary) or 2 bytes per value (ASCII).
    uint64_t min_record = 0;
    for (const Property& p : e.properties)
      min_record += format == PlyFormat::kAscii
                        ? 2
                        : static_cast<uint64_t>(TypeSize(p.count_type.empty() ? p.type : p.count_type));
    if (min_record > 0 && e.count > body.left() / min_record + 1)
      return CorruptStreamError(name + ": PLY element '" + e.name + "' declares " + std::to_string(e.count) +
                                " records, more than the " + std::to_string(body.left()) + " bytes left can hold");
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    // An element without properties has no bytes to read, whatever its count.
    if (e.properties.empty() && !is_vertex && !is_face) continue;
    int xyz[3] = {-1, -1, -1};
    int indices = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      for (int c = 0; c < 3; ++c)
        if (is_vertex && p.count_type.empty() && p.name == std::string(1, static_cast<char>('x' + c)))
          xyz[c] = static_cast<int>(i);
      if (is_face && !p.count_type.empty() && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = static_cast<int>(i);
    }
    if (is_vertex) {
      if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
        return CorruptStreamError(name + ": PLY element 'vertex' lacks a scalar x, y or z property");
      have_vertices = true;
      num_vertices = e.count;
      mesh->positions.reserve(static_cast<size_t>(3 * e.count));
    }
    if (is_face && indices < 0)
      return CorruptStreamError(name + ": PLY element 'face' has no list property vertex_indices");
    std::vector<double> list;
    for (uint64_t r = 0; r < e.count; ++r) {
      double xyz_value[3] = {0, 0, 0};
      for (size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (p.count_type.empty()) {
          double v = 0;
          RETURN_IF_ERROR(body.Value(p.type, &v));
          for (int c = 0; c < 3; ++c)
            if (static_cast<int>(i) == xyz[c]) xyz_value[c] = v;
          continue;
        }
        double n = 0;
        RETURN_IF_ERROR(body.Value(p.count_type, &n));
        if (n < 0 || n > static_cast<double>(body.left()))
          return CorruptStreamError(name + ": PLY element '" + e.name + "' record " + std::to_string(r) + ": list of " +
                                    std::to_string(n) + " items is longer than the file");
        list.resize(static_cast<size_t>(n));
        for (double& v : list) RETURN_IF_ERROR(body.Value(p.type, &v));
        if (static_cast<int>(i) != indices) continue;
        if (list.size() < 3)
          return CorruptStreamError(name + ": PLY face " + std::to_string(r) + " has fewer than 3 vertices");
        for (double v : list)
          if (!(v >= 0 && v < static_cast<double>(num_vertices)) || !have_vertices)
            return CorruptStreamError(name + ": PLY face " + std::to_string(r) + ": vertex index " + std::to_string(v) +
                                      " out of range [0, " + std::to_string(num_vertices) + ")");
        for (size_t k = 1; k + 1 < list.size(); ++k)
          for (size_t c : {size_t{0}, k, k + 1}) mesh->triangles.push_back(static_cast<int32_t>(list[c]));
      }
      if (is_vertex) {
        for (int c = 0; c < 3; ++c) {
          if (!std::isfinite(xyz_value[c]))
            return CorruptStreamError(name + ": PLY vertex " + std::to_string(r) + " is not finite");
          mesh->positions.push_back(xyz_value[c]);
        }
      }
    }
  }
  if (!have_vertices || num_vertices == 0) return CorruptStreamError(name + ": PLY file has no vertices");
  if (num_vertices > static_cast<uint64_t>(kMaxStreamVertexFrames))
    return CorruptStreamError(name + ": PLY file has too many vertices");
  return Status::Ok();
}

StatusOr<Animation> ReadPlySequence(const std::string& path) {
  std::vector<std::string> files;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    files.push_back(path);
  } else {
    ASSIGN_OR_RETURN(files, ListFrameFiles(path, ".ply"));
  }
  PlyMesh first, mesh;
  PositionMatrix positions;
  for (size_t f = 0; f < files.size(); ++f) {
    ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(files[f]));
    PlyMesh& m = f == 0 ? first : mesh;
    RETURN_IF_ERROR(ParsePly(bytes, files[f], &m));
    if (f == 0) {
      const int64_t cols = static_cast<int64_t>(first.positions.size());
      if (static_cast<double>(cols / 3) * static_cast<double>(files.size()) >
          static_cast<double>(kMaxStreamVertexFrames))
        return InvalidArgumentError(path + ": " + std::to_string(files.size()) + " frames of " +
                                    std::to_string(cols / 3) + " vertices is more than 2^28 vertex positions");
      positions.resize(static_cast<Eigen::Index>(files.size()), cols);
    } else if (m.positions.size() != first.positions.size()) {
      return CorruptStreamError(files[f] + ": frame " + std::to_string(f) + " has " +
                                std::to_string(m.positions.size() / 3) + " vertices, frame 0 (" + files[0] + ") " +
                                std::to_string(first.positions.size() / 3));
    } else if (m.triangles != first.triangles) {
      return CorruptStreamError(files[f] + ": frame " + std::to_string(f) + " has other triangles than frame 0 (" +
                                files[0] + "): " + std::to_string(m.triangles.size() / 3) + " against " +
                                std::to_string(first.triangles.size() / 3) + "; the connectivity must stay constant");
    }
    std::copy(m.positions.begin(), m.positions.end(), positions.row(static_cast<Eigen::Index>(f)).data());
  }
  TriangleMatrix triangles(static_cast<Eigen::Index>(first.triangles.size() / 3), 3);
  std::copy(first.triangles.begin(), first.triangles.end(), triangles.data());
  AnimationMetadata metadata;
  metadata.source = path;
  return Animation(std::move(positions), std::move(triangles), std::move(metadata));
}

std::string FormatPlyFrame(const Animation& animation, int f, bool ascii) {
  const int nv = animation.num_vertices(), nt = animation.num_triangles();
  std::string out = "ply\nformat ";
  out += ascii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment famcbench\nelement vertex " + std::to_string(nv) + "\n";
  for (const char* c : {"x", "y", "z"}) out += std::string("property ") + (ascii ? "double " : "float ") + c + "\n";
  out += "element face " + std::to_string(nt) + "\nproperty list uchar int vertex_indices\nend_header\n";
  char buf[32];
  auto put = [&](auto v) {
    const auto bytes = std::bit_cast<std::array<char, sizeof(v)>>(v);
    out.append(bytes.data(), bytes.size());
  };
  for (int v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) {
      const double x = animation.vertex(f, v)[c];
      if (ascii) {
        const auto r = std::to_chars(buf, buf + sizeof(buf), x);
        out.append(buf, r.ptr);
        out += c < 2 ? ' ' : '\n';
      } else {
        put(static_cast<float>(x));
      }
    }
  }
  for (int t = 0; t < nt; ++t) {
    if (ascii) {
      out += '3';
      for (int c = 0; c < 3; ++c) out += ' ' + std::to_string(animation.triangles()(t, c));
      out += '\n';
    } else {
      put(uint8_t{3});
      for (int c = 0; c < 3; ++c) put(static_cast<int32_t>(animation.triangles()(t, c)));
    }
  }
  return out;
}

Status WritePlySequence(const Animation& animation, const std::string& pattern, bool ascii, bool remove_stale) {
  if (!ascii) RETURN_IF_ERROR(animation.CheckFloat32Range(pattern));
  return WriteFrameFiles(animation, pattern, ".ply", remove_stale,
                         [&](int f) { return FormatPlyFrame(animation, f, ascii); });
}

}  // namespace famc
