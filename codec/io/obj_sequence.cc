#include "codec/io/obj_sequence.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>

#include "codec/core/file_io.h"
#include "codec/core/thread_exceptions.h"
#include "codec/io/io_util.h"

namespace famc {
namespace {

namespace fs = std::filesystem;

inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline const char* SkipBlanks(const char* p, const char* e) {
  while (p < e && IsBlank(*p)) ++p;
  return p;
}
inline const char* SkipToken(const char* p, const char* e) {
  while (p < e && !IsBlank(*p)) ++p;
  return p;
}
std::string Token(const char* p, const char* e) { return std::string(p, SkipToken(p, e)); }

Status LineError(const std::string& name, int line, const std::string& what) {
  return CorruptStreamError(name + ": line " + std::to_string(line) + ": " + what);
}

// A pattern split around its one integer conversion: prefix + spec(n) + suffix
// (prefix and suffix with "%%" already turned into '%').
struct ParsedPattern {
  std::string folder;  // "" = current folder
  std::string prefix;
  std::string spec;  // the conversion, e.g. "%04d"
  std::string suffix;
};

bool ParsePattern(const std::string& path, ParsedPattern* out) {
  const fs::path p(path);
  const std::string folder = p.parent_path().string();
  const std::string file = p.filename().string();
  if (folder.find('%') != std::string::npos) return false;
  ParsedPattern r;
  r.folder = folder;
  int conversions = 0;
  for (size_t i = 0; i < file.size(); ++i) {
    if (file[i] != '%') {
      (conversions ? r.suffix : r.prefix) += file[i];
      continue;
    }
    if (i + 1 < file.size() && file[i + 1] == '%') {
      (conversions ? r.suffix : r.prefix) += '%';
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < file.size() && std::strchr("0-+ #", file[j]) != nullptr) ++j;
    while (j < file.size() && std::isdigit(static_cast<unsigned char>(file[j]))) ++j;
    if (j >= file.size() || std::strchr("diu", file[j]) == nullptr) return false;
    if (++conversions > 1) return false;
    r.spec = file.substr(i, j + 1 - i);
    i = j;
  }
  if (conversions != 1) return false;
  *out = std::move(r);
  return true;
}

std::string FormatPattern(const ParsedPattern& p, int64_t number, bool with_folder) {
  // The spec is validated by ParsePattern ("%[flags][width]d"); widen it to int64.
  const std::string spec = p.spec.substr(0, p.spec.size() - 1) + "lld";
  char buf[64];
  std::snprintf(buf, sizeof(buf), spec.c_str(), static_cast<long long>(number));
  std::string name = p.prefix + buf + p.suffix;
  if (!with_folder || p.folder.empty()) return name;
  return (fs::path(p.folder) / name).string();
}

// The regular files (or links to one) of `folder` whose name is exactly the
// pattern formatted with some number, as (number, path), by number.
std::vector<std::pair<int64_t, std::string>> MatchPattern(const ParsedPattern& p, const std::string& folder,
                                                          std::error_code* ec) {
  // Matching by formatting back (below) is exact for every flag and width
  // without re-implementing printf's parsing rules.
  std::vector<std::pair<int64_t, std::string>> numbered;
  for (const auto& entry : fs::directory_iterator(folder, *ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= p.prefix.size() + p.suffix.size() || !name.starts_with(p.prefix) || !name.ends_with(p.suffix)) {
      continue;
    }
    const std::string_view middle =
        std::string_view(name).substr(p.prefix.size(), name.size() - p.prefix.size() - p.suffix.size());
    // Leading blanks or a sign (flags " " and "+") are part of the formatted text.
    const size_t first_digit = middle.find_first_not_of(" +");
    if (first_digit == std::string_view::npos) continue;
    int64_t number = 0;
    const auto [ptr, rc] = std::from_chars(middle.data() + first_digit, middle.data() + middle.size(), number);
    if (rc != std::errc() || ptr != middle.data() + middle.size()) continue;
    // Exact match only: with "%d", "01.obj" is not frame 1.
    std::error_code type_ec;
    if (FormatPattern(p, number, false) != name || !entry.is_regular_file(type_ec)) continue;
    numbered.emplace_back(number, (fs::path(folder) / name).string());
  }
  std::sort(numbered.begin(), numbered.end());
  return numbered;
}

// Parses one frame into `mesh` and copies its positions into `row` after
// checking it against frame 0.
Status ReadFrameInto(const std::string& path, const ObjMesh& first, const std::string& first_path, ObjMesh* mesh,
                     double* row) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  RETURN_IF_ERROR(ParseObj(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path, mesh));
  if (mesh->num_vertices() != first.num_vertices()) {
    return CorruptStreamError(path + ": has " + std::to_string(mesh->num_vertices()) + " vertices, frame 0 (" +
                              first_path + ") has " + std::to_string(first.num_vertices()));
  }
  if (mesh->triangles != first.triangles) {
    const int common = std::min(mesh->num_triangles(), first.num_triangles());
    int t = 0;
    while (t < common && std::equal(mesh->triangles.begin() + 3 * t, mesh->triangles.begin() + 3 * t + 3,
                                    first.triangles.begin() + 3 * t)) {
      ++t;
    }
    if (t == common) {
      return CorruptStreamError(path + ": face list differs from frame 0 (" + first_path +
                                "): " + std::to_string(mesh->num_triangles()) + " triangles here, " +
                                std::to_string(first.num_triangles()) + " in frame 0");
    }
    // Appends rather than "(" + ... because GCC 12 -O2 warns falsely
    // (-Wrestrict, GCC bug 105329) on a literal + std::string.
    auto tri = [](const std::vector<int32_t>& v, int k) {
      std::string s(1, '(');
      for (int c = 0; c < 3; ++c) {
        if (c > 0) s += ' ';
        s += std::to_string(v[3 * k + c] + 1);
      }
      s += ')';
      return s;
    };
    return CorruptStreamError(path + ": line " + std::to_string(mesh->triangle_lines[t]) +
                              ": face list differs from frame 0 (" + first_path + "): triangle " + std::to_string(t) +
                              " is " + tri(mesh->triangles, t) + " here, " + tri(first.triangles, t) +
                              " in frame 0 (line " + std::to_string(first.triangle_lines[t]) + ")");
  }
  std::copy(mesh->positions.begin(), mesh->positions.end(), row);
  return Status::Ok();
}

}  // namespace

TriangleMatrix ObjMesh::ToTriangleMatrix() const {
  TriangleMatrix t(num_triangles(), 3);
  std::copy(triangles.begin(), triangles.end(), t.data());
  return t;
}

// One pass over the buffer, a line at a time (memchr finds the line end):
// only the "v " and "f " lines are looked at, everything else is skipped
// without tokenizing, which is most of the speed on the Chicken files.
Status ParseObj(std::string_view text, const std::string& name, ObjMesh* mesh) {
  mesh->positions.clear();
  mesh->triangles.clear();
  mesh->triangle_lines.clear();
  std::vector<int32_t> polygon;  // one face's indices before triangulation
  const char* p = text.data();
  const char* const end = p + text.size();
  int line = 0;
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    if (eol == nullptr) eol = end;
    const char* q = SkipBlanks(p, eol);
    p = eol == end ? end : eol + 1;
    if (eol - q < 2 || !IsBlank(q[1])) continue;  // not "v " or "f ": ignored
    if (q[0] == 'v') {
      q += 2;
      for (int k = 0; k < 3; ++k) {
        q = SkipBlanks(q, eol);
        const char* start = q;
        if (q < eol && *q == '+') ++q;  // from_chars does not take a leading '+'
        double value = 0;
        const auto [ptr, ec] = std::from_chars(q, eol, value);
        if (ec == std::errc::result_out_of_range) {
          return LineError(name, line, "coordinate '" + Token(start, eol) + "' is out of double range");
        }
        if (ec != std::errc() || (ptr < eol && !IsBlank(*ptr))) {
          return LineError(
              name, line,
              start < eol ? "bad coordinate '" + Token(start, eol) + "'" : "a 'v' line needs 3 coordinates");
        }
        if (!std::isfinite(value)) {
          return LineError(name, line, "coordinate '" + Token(start, eol) + "' is not finite");
        }
        mesh->positions.push_back(value);
        q = ptr;
      }
    } else if (q[0] == 'f') {
      q += 2;
      polygon.clear();
      // Relative indices count back from the vertices defined before this line.
      const int64_t defined = static_cast<int64_t>(mesh->positions.size() / 3);
      while (true) {
        q = SkipBlanks(q, eol);
        if (q >= eol || *q == '#') break;
        int64_t index = 0;
        auto [ptr, ec] = std::from_chars(q, eol, index);
        if (ec != std::errc() || (ptr < eol && !IsBlank(*ptr) && *ptr != '/')) {
          return LineError(name, line, "bad vertex index '" + Token(q, eol) + "'");
        }
        int64_t v = 0;
        if (index > 0) {
          v = index - 1;
        } else if (index < 0) {
          v = defined + index;
          if (v < 0) {
            return LineError(name, line,
                             "relative vertex index " + std::to_string(index) + " refers before the first vertex (" +
                                 std::to_string(defined) + " defined so far)");
          }
        } else {
          return LineError(name, line, "vertex index 0 is not valid (OBJ indices start at 1)");
        }
        if (v >= std::numeric_limits<int32_t>::max()) {
          return LineError(name, line, "vertex index " + std::to_string(index) + " is too large");
        }
        polygon.push_back(static_cast<int32_t>(v));
        q = SkipToken(ptr, eol);  // the /vt/vn part
      }
      if (polygon.size() < 3) {
        return LineError(name, line,
                         "face with " + std::to_string(polygon.size()) + " vertices (a face needs at least 3)");
      }
      for (size_t i = 1; i + 1 < polygon.size(); ++i) {
        mesh->triangles.insert(mesh->triangles.end(), {polygon[0], polygon[i], polygon[i + 1]});
        mesh->triangle_lines.push_back(line);
      }
    }
  }
  // Positive indices may name vertices defined later in the file, so the
  // range check waits for the final count.
  const int32_t num_vertices = mesh->num_vertices();
  for (size_t i = 0; i < mesh->triangles.size(); ++i) {
    if (mesh->triangles[i] >= num_vertices) {
      return LineError(name, mesh->triangle_lines[i / 3],
                       "vertex index " + std::to_string(mesh->triangles[i] + 1) + " out of range: the file has " +
                           std::to_string(num_vertices) + " vertices");
    }
  }
  return Status::Ok();
}

StatusOr<ObjMesh> ReadObjFile(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  ObjMesh mesh;
  RETURN_IF_ERROR(ParseObj(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path, &mesh));
  return mesh;
}

// No std::regex and no allocation: the comparator runs O(F log F) times.
bool NaturalLess(std::string_view a, std::string_view b) {
  auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      size_t ie = i, je = j;
      while (ie < a.size() && digit(a[ie])) ++ie;
      while (je < b.size() && digit(b[je])) ++je;
      size_t ai = i, bj = j;
      while (ai + 1 < ie && a[ai] == '0') ++ai;
      while (bj + 1 < je && b[bj] == '0') ++bj;
      // Without leading zeros, a longer run is a larger number.
      if (ie - ai != je - bj) return ie - ai < je - bj;
      const int c = a.substr(ai, ie - ai).compare(b.substr(bj, je - bj));
      if (c != 0) return c < 0;
      if (ie - i != je - j) return ie - i < je - j;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

bool IsFramePattern(const std::string& path) {
  ParsedPattern p;
  return ParsePattern(path, &p);
}

StatusOr<std::string> FormatFramePath(const std::string& pattern, int64_t number) {
  ParsedPattern p;
  if (!ParsePattern(pattern, &p)) {
    return InvalidArgumentError(pattern +
                                ": not a frame pattern (need exactly one %d-style "
                                "integer conversion in the file name)");
  }
  return FormatPattern(p, number, true);
}

StatusOr<std::vector<std::string>> ListObjSequence(const std::string& folder_or_pattern) {
  return ListFrameFiles(folder_or_pattern, ".obj");
}

StatusOr<std::vector<std::string>> ListFrameFiles(const std::string& folder_or_pattern, const std::string& extension) {
  std::error_code ec;
  std::vector<std::string> files;
  if (fs::is_directory(folder_or_pattern, ec)) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(folder_or_pattern, ec)) {
      if (!entry.is_regular_file(ec)) continue;
      const std::string name = entry.path().filename().string();
      if (io_internal::LowerExtension(name) == extension) names.push_back(name);
    }
    if (ec) return IoError(folder_or_pattern + ": cannot list folder: " + ec.message());
    if (names.empty()) return IoError(folder_or_pattern + ": folder has no " + extension + " files");
    std::sort(names.begin(), names.end(), NaturalLess);
    for (const std::string& n : names) files.push_back((fs::path(folder_or_pattern) / n).string());
    return files;
  }
  ParsedPattern p;
  if (!ParsePattern(folder_or_pattern, &p)) {
    return IoError(folder_or_pattern + ": no such folder, and not a frame pattern like frame_%04d" + extension);
  }
  const std::string folder = p.folder.empty() ? "." : p.folder;
  if (!fs::is_directory(folder, ec)) {
    return IoError(folder_or_pattern + ": folder " + folder + " does not exist");
  }
  std::vector<std::pair<int64_t, std::string>> numbered = MatchPattern(p, folder, &ec);
  if (ec) return IoError(folder + ": cannot list folder: " + ec.message());
  if (numbered.empty()) {
    return IoError(folder_or_pattern + ": no file in folder " + folder + " matches the pattern");
  }
  for (auto& [n, path] : numbered) files.push_back(std::move(path));
  return files;
}

StatusOr<Animation> ReadObjFrames(const std::vector<std::string>& files, const std::string& name) {
  if (files.empty()) return InvalidArgumentError(name + ": no OBJ frames given");
  // Frame 0 first, alone: it fixes V and the face list every other frame is
  // checked against, and the size of the position matrix they are parsed into.
  ASSIGN_OR_RETURN(const ObjMesh first, ReadObjFile(files[0]));
  if (first.num_vertices() == 0) return CorruptStreamError(files[0] + ": has no 'v' lines");
  const int num_frames = static_cast<int>(files.size());
  const Eigen::Index cols = 3 * static_cast<Eigen::Index>(first.num_vertices());
  PositionMatrix positions(num_frames, cols);
  std::copy(first.positions.begin(), first.positions.end(), positions.data());

  std::vector<Status> status(files.size());
  // Frames after the lowest bad frame found so far are skipped; every frame
  // before it is still parsed, so the error reported is deterministic.
  std::atomic<int> first_bad(num_frames);
#pragma omp parallel
  {
    ObjMesh mesh;  // per thread, so its buffers are reused frame after frame
                   // Dynamic: file sizes and the page cache make frame times uneven.
#pragma omp for schedule(dynamic, 1)
    for (int f = 1; f < num_frames; ++f) {
      if (f > first_bad.load(std::memory_order_relaxed)) continue;
      // Nothing may leave the OpenMP region (thread_exceptions.h).
      Status s = CatchExceptions(files[static_cast<size_t>(f)], [&] {
        return ReadFrameInto(files[static_cast<size_t>(f)], first, files[0], &mesh, positions.data() + f * cols);
      });
      if (!s.ok()) {
        status[static_cast<size_t>(f)] = std::move(s);
        int current = first_bad.load();
        while (f < current && !first_bad.compare_exchange_weak(current, f)) {
        }
      }
    }
  }
  for (const Status& s : status) RETURN_IF_ERROR(s);
  AnimationMetadata metadata;
  metadata.source = name;
  return Animation(std::move(positions), first.ToTriangleMatrix(), std::move(metadata));
}

StatusOr<Animation> ReadObjSequence(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return ReadObjFrames({path}, path);
  ASSIGN_OR_RETURN(const std::vector<std::string> files, ListObjSequence(path));
  return ReadObjFrames(files, path);
}

std::string FormatObjFrame(const Animation& animation, int f) {
  std::string text;
  const int nv = animation.num_vertices();
  const int nt = animation.num_triangles();
  // About 3 x 20 characters per vertex line: one allocation per frame.
  text.reserve(static_cast<size_t>(nv) * 64 + static_cast<size_t>(nt) * 24);
  char buf[32];
  const auto frame = animation.frame(f);
  for (int v = 0; v < nv; ++v) {
    text += 'v';
    for (int c = 0; c < 3; ++c) {
      text += ' ';
      const auto r = std::to_chars(buf, buf + sizeof(buf), frame(v, c));
      text.append(buf, r.ptr);
    }
    text += '\n';
  }
  const TriangleMatrix& t = animation.triangles();
  for (int i = 0; i < nt; ++i) {
    text += 'f';
    for (int c = 0; c < 3; ++c) {
      text += ' ';
      const auto r = std::to_chars(buf, buf + sizeof(buf), t(i, c) + 1);
      text.append(buf, r.ptr);
    }
    text += '\n';
  }
  return text;
}

Status CheckObjSequenceOutput(const std::string& pattern) {
  std::error_code ec;
  if (fs::is_directory(pattern, ec)) {
    return InvalidArgumentError(pattern + ": is a folder; name the frame files in it with a printf pattern, e.g. " +
                                (fs::path(pattern) / "frame_%04d.obj").string());
  }
  // Not created on demand: a typo in the folder should fail, not scatter files.
  const fs::path folder = fs::path(pattern).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec)) {
    return IoError(pattern + ": folder " + folder.string() + " does not exist");
  }
  return Status::Ok();
}

Status WriteObjSequence(const Animation& animation, const std::string& pattern, bool remove_stale) {
  return WriteFrameFiles(animation, pattern, ".obj", remove_stale, [&](int f) { return FormatObjFrame(animation, f); });
}

Status WriteFrameFiles(const Animation& animation, const std::string& pattern, const std::string& extension,
                       bool remove_stale, const std::function<std::string(int)>& format_frame) {
  RETURN_IF_ERROR(animation.Validate(pattern));
  RETURN_IF_ERROR(CheckObjSequenceOutput(pattern));
  const int num_frames = animation.num_frames();
  std::vector<std::string> targets;
  ParsedPattern parsed;
  const bool is_pattern = ParsePattern(pattern, &parsed);
  if (is_pattern) {
    for (int f = 0; f < num_frames; ++f) targets.push_back(FormatPattern(parsed, f + 1, true));
  } else if (io_internal::LowerExtension(pattern) == extension && num_frames == 1) {
    targets.push_back(pattern);
  } else {
    return InvalidArgumentError(pattern + ": a " + extension + " sequence of " + std::to_string(num_frames) +
                                " frames needs a printf pattern with one integer conversion, "
                                "e.g. out/frame_%04d" +
                                extension);
  }
  // Before anything is written: a target that is a folder (or a link to a
  // missing folder), and the stale frames.
  for (const std::string& t : targets) RETURN_IF_ERROR(CheckOutputPath(t));
  std::vector<std::string> stale;
  std::error_code ec;
  if (is_pattern) {
    const std::string list_folder = parsed.folder.empty() ? "." : parsed.folder;
    for (auto& [number, path] : MatchPattern(parsed, list_folder, &ec))
      if (number < 1 || number > num_frames) stale.push_back(std::move(path));
    if (ec) return IoError(list_folder + ": cannot list folder: " + ec.message());
  }
  if (!stale.empty() && !remove_stale) {
    // A reader of the pattern (or the folder) would take them for frames of
    // the new sequence.
    std::string names;
    for (size_t i = 0; i < stale.size(); ++i) {
      if (i == 3 && stale.size() > 4) {
        names += ", ...";
        i = stale.size() - 1;
      }
      if (i > 0) names += ", ";
      names += stale[i];
    }
    return InvalidArgumentError(pattern + ": " + std::to_string(stale.size()) + " older frame file" +
                                (stale.size() == 1 ? "" : "s") + " outside the " + std::to_string(num_frames) +
                                " frames written would be read as part of the sequence (" + names +
                                "): remove them, or use --remove-stale to remove them with the write");
  }
  // Every temporary is written (in parallel) and closed before any rename,
  // so at most one file is open per thread whatever F is; the group keeps
  // each old frame until every new one is in place.
  AtomicFileGroup group;
  std::vector<AtomicFileWriter*> writers;
  for (const std::string& t : targets) writers.push_back(&group.Add(t));
  std::vector<Status> status(targets.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int f = 0; f < num_frames; ++f) {
    AtomicFileWriter& w = *writers[static_cast<size_t>(f)];
    Status s = w.Open();
    if (s.ok()) s = w.Write(format_frame(f));
    if (s.ok()) s = w.Close();
    status[static_cast<size_t>(f)] = std::move(s);
  }
  for (const Status& s : status) RETURN_IF_ERROR(s);  // the group removes the temporaries
  for (std::string& path : stale) group.Remove(std::move(path));
  return group.Commit();
}

}  // namespace famc
