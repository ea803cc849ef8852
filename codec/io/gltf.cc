#include "codec/io/gltf.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <string_view>
#include <sys/stat.h>
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include "codec/core/byte_io.h"
#include "codec/core/file_io.h"
#include "codec/io/io_util.h"

namespace famc {
namespace {

using rig::Interpolation;
using rig::Rig;
using rig::Track;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Required extensions that change no position (the reader ignores materials
// and images, and reads every component type KHR_mesh_quantization allows).
bool HarmlessExtension(const std::string& e) {
  return e == "KHR_mesh_quantization" || e == "KHR_texture_transform" || e == "KHR_texture_basisu" ||
         e.rfind("KHR_materials_", 0) == 0;
}

// tinygltf's file callbacks: no path expansion, our reader, images skipped,
// and no file at all for bytes given in memory.
// The name under which a .glb's BIN chunk, read into a vector of its own
// (ReadGlbParts), is handed to tinygltf as buffer 0's external file, under
// the file's folder. ReadGlbParts falls back when a uri of the file is
// already this name, so no other buffer or image can be served the chunk.
constexpr char kBinChunkUri[] = "famc:glb-bin-chunk";

struct FsContext {
  bool allow_files = true;
  // The BIN chunk, until tinygltf reads bin_path (buffer 0's file
  // kBinChunkUri under the base directory) once: swapped in, not copied.
  std::vector<unsigned char>* bin = nullptr;
  std::string bin_path;
};

bool IsBinChunk(const std::string& path, const FsContext& context) {
  return context.bin != nullptr && path == context.bin_path;
}

bool IsImagePath(const std::string& path) {
  const std::string ext = io_internal::LowerExtension(path);
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".ktx2" || ext == ".webp" || ext == ".basis";
}

bool FsFileExists(const std::string& path, void* user) {
  if (IsBinChunk(path, *static_cast<FsContext*>(user))) return true;
  if (!static_cast<FsContext*>(user)->allow_files) return false;
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string FsExpand(const std::string& path, void*) { return path; }
bool FsRead(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  FsContext& context = *static_cast<FsContext*>(user);
  if (IsBinChunk(path, context)) {
    out->swap(*context.bin);  // no copy
    context.bin = nullptr;
    return true;
  }
  if (!static_cast<FsContext*>(user)->allow_files) {
    *err = "external file '" + path + "' refused (bytes given in memory)";
    return false;
  }
  if (IsImagePath(path)) {  // images are never decoded: no need to read them
    out->clear();
    return true;
  }
  auto bytes = ReadFileBytes(path);
  if (!bytes.ok()) {
    *err = bytes.status().message();
    return false;
  }
  *out = std::move(*bytes);
  return true;
}
bool FsWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  *err = "writing refused";
  return false;
}
bool SkipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

class GltfReader {
 public:
  // release: called once the rig holds everything (before evaluation), to
  // free the model's buffers and the file's bytes; may be empty.
  // The model's buffers stay until the evaluation when a morph target
  // reads its values in them (MorphOffsets::Borrowing).
  GltfReader(tinygltf::Model& model, std::string file, std::function<void()> release = {})
      : m_(model), file_(std::move(file)), release_(std::move(release)) {}

  StatusOr<Animation> Read(const AssetOptions& options, AssetInfo* info) {
    for (const std::string& e : m_.extensionsRequired)
      if (!HarmlessExtension(e))
        return UnimplementedError(file_ + ": requires the glTF extension " + e + ", which famcbench does not read");
    RETURN_IF_ERROR(ReadNodes());
    RETURN_IF_ERROR(ReadSkins());
    RETURN_IF_ERROR(ReadScene());
    AssetInfo local;
    AssetInfo& out = info ? *info : local;
    out.reader = "tinygltf " FAMC_TINYGLTF_VERSION;
    out.nodes = static_cast<int>(m_.nodes.size());
    out.meshes = static_cast<int>(m_.meshes.size());
    out.primitives = static_cast<int>(rig_.primitives.size());
    out.skins = static_cast<int>(m_.skins.size());
    for (const auto& s : m_.skins) out.joints += static_cast<int>(s.joints.size());
    for (const auto& p : rig_.primitives) out.morph_targets += static_cast<int>(p.targets.size());
    for (const auto& mesh : m_.meshes) out.mesh_names.push_back(mesh.name);
    return rig::EvaluateChosenAnimation(
        &rig_, static_cast<int>(m_.animations.size()),
        [this](int a, AssetAnimationInfo* ai, Rig* rig) { return ReadAnimation(a, ai, rig); }, options, file_, &out,
        [this] {
          if (!borrowed_ && release_) release_();
        });
  }

 private:
  Status Error(const std::string& what) const { return CorruptStreamError(file_ + ": " + what); }

  // Reads accessor `index` as count x width doubles (normalized integers
  // mapped as glTF 3.11 says), checking every byte it touches first.
  Status ReadAccessor(int index, const std::string& what, std::vector<int> types, bool ints, std::vector<double>* out,
                      size_t* count_out, int* width_out) const {
    const std::string where = "accessor " + std::to_string(index) + " (" + what + ")";
    if (index < 0 || index >= static_cast<int>(m_.accessors.size())) return Error(where + ": no such accessor");
    const tinygltf::Accessor& a = m_.accessors[static_cast<size_t>(index)];
    if (std::find(types.begin(), types.end(), a.type) == types.end())
      return Error(where + ": type " + std::to_string(a.type) + " is not allowed here");
    const int width = tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type));
    if (width <= 0) return Error(where + ": unknown type");
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType));
    if (csize <= 0) return Error(where + ": unknown component type " + std::to_string(a.componentType));
    if (!ints && !a.normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT &&
        std::find(m_.extensionsUsed.begin(), m_.extensionsUsed.end(), "KHR_mesh_quantization") ==
            m_.extensionsUsed.end())
      return Error(where + ": integer components need normalized or KHR_mesh_quantization");
    const size_t count = a.count;
    out->clear();
    if (a.bufferView >= 0) {
      RETURN_IF_ERROR(
          ReadElements(where, a.bufferView, a.byteOffset, count, a.componentType, width, a.normalized, ints, out));
    } else {
      // No view: zeros (with sparse values, glTF 3.6.2.3). Bounded by the
      // sparse values that must be in a buffer, or by the accessor being empty.
      if (!a.sparse.isSparse && count > 0) return Error(where + ": no bufferView and no sparse values");
      if (a.sparse.isSparse && count > 16 * (static_cast<size_t>(a.sparse.count) + 1) + (size_t{1} << 20))
        return Error(where + ": " + std::to_string(count) + " elements from " + std::to_string(a.sparse.count) +
                     " sparse values");
      out->assign(count * static_cast<size_t>(width), 0.0);
    }
    if (a.sparse.isSparse) {
      if (a.sparse.count < 0 || static_cast<size_t>(a.sparse.count) > count)
        return Error(where + ": sparse count " + std::to_string(a.sparse.count) + " exceeds count " +
                     std::to_string(count));
      const size_t n = static_cast<size_t>(a.sparse.count);
      std::vector<double> indices, values;
      RETURN_IF_ERROR(ReadElements(where + " sparse indices", a.sparse.indices.bufferView,
                                   static_cast<size_t>(std::max(0, a.sparse.indices.byteOffset)), n,
                                   a.sparse.indices.componentType, 1, false, true, &indices));
      RETURN_IF_ERROR(ReadElements(where + " sparse values", a.sparse.values.bufferView,
                                   static_cast<size_t>(std::max(0, a.sparse.values.byteOffset)), n, a.componentType,
                                   width, a.normalized, ints, &values));
      for (size_t i = 0; i < n; ++i) {
        if (!(indices[i] >= 0 && indices[i] < static_cast<double>(count)))
          return Error(where + ": sparse index " + std::to_string(indices[i]) + " out of range");
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(i * static_cast<size_t>(width)), width,
                    out->begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(indices[i]) * width));
      }
    }
    for (size_t i = 0; i < out->size(); ++i)
      if (!std::isfinite((*out)[i]))
        return Error(where + ": element " + std::to_string(i / static_cast<size_t>(width)) + " is not finite");
    *count_out = count;
    *width_out = width;
    return Status::Ok();
  }

  // The `count` float32 VEC3 values of accessor `index` where they lie in
  // their buffer, when they can be read there as they are: not normalized,
  // not sparse, tightly packed and aligned, inside their view and buffer,
  // every one finite, and sharing no byte with a target read in place
  // before (each releases its pages when it is spent, which must not take
  // another's values: two targets or two instances of a mesh may name the
  // same accessor). Else nullptr, and ReadAccessor reads them (or names
  // what is wrong with them).
  float* FloatsInPlace(int index, size_t count) {
    if (index < 0 || index >= static_cast<int>(m_.accessors.size())) return nullptr;
    const tinygltf::Accessor& a = m_.accessors[static_cast<size_t>(index)];
    if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || a.normalized ||
        a.sparse.isSparse || a.count != count)
      return nullptr;
    const size_t bytes = count * 3 * sizeof(float);
    const StatusOr<Elements> elements = ElementBytes("", a.bufferView, a.byteOffset, count, 3 * sizeof(float));
    if (!elements.ok() || elements->stride != 3 * sizeof(float)) return nullptr;
    // The model is this reader's to change (m_ is not const): the pages of a
    // spent target are released in it.
    unsigned char* begin = const_cast<unsigned char*>(elements->base);
    if (reinterpret_cast<uintptr_t>(begin) % alignof(float) != 0) return nullptr;
    const unsigned char* end = begin + bytes;
    // The ranges taken are disjoint, so only the last one starting before
    // `end` can overlap [begin, end).
    if (auto after = borrowed_ranges_.lower_bound(end);
        after != borrowed_ranges_.begin() && std::prev(after)->second > begin)
      return nullptr;
    float* values = reinterpret_cast<float*>(begin);
    for (size_t i = 0; i < 3 * count; ++i)
      if (!std::isfinite(values[i])) return nullptr;
    borrowed_ranges_.emplace(begin, end);
    return values;
  }

  // Where `count` elements of `elem` bytes start, from `offset` in
  // bufferView `view_index`, and their stride (the view's, else `elem`),
  // once every byte of them is checked to lie in the view and the view in
  // its buffer.
  struct Elements {
    const uint8_t* base = nullptr;
    size_t stride = 0;
  };
  StatusOr<Elements> ElementBytes(const std::string& where, int view_index, size_t offset, size_t count,
                                  size_t elem) const {
    if (view_index < 0 || view_index >= static_cast<int>(m_.bufferViews.size()))
      return Error(where + ": bufferView " + std::to_string(view_index) + " does not exist");
    const tinygltf::BufferView& view = m_.bufferViews[static_cast<size_t>(view_index)];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(m_.buffers.size()))
      return Error(where + ": bufferView " + std::to_string(view_index) + ": buffer " + std::to_string(view.buffer) +
                   " does not exist");
    const size_t have = m_.buffers[static_cast<size_t>(view.buffer)].data.size();
    if (view.byteLength > have || view.byteOffset > have - view.byteLength)
      return Error(where + ": bufferView " + std::to_string(view_index) + " (offset " +
                   std::to_string(view.byteOffset) + ", " + std::to_string(view.byteLength) +
                   " bytes) lies outside buffer " + std::to_string(view.buffer) + " of " + std::to_string(have) +
                   " bytes");
    const size_t stride = view.byteStride ? view.byteStride : elem;
    if (stride < elem) return Error(where + ": byteStride " + std::to_string(stride) + " < element size");
    if (count > 0) {
      // offset + (count - 1)·stride + elem <= byteLength, without overflow.
      if (offset > view.byteLength || elem > view.byteLength - offset ||
          count - 1 > (view.byteLength - offset - elem) / stride)
        return Error(where + ": " + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes (stride " +
                     std::to_string(stride) + ", offset " + std::to_string(offset) + ") do not fit in bufferView " +
                     std::to_string(view_index) + " of " + std::to_string(view.byteLength) +
                     " bytes: the buffer is shorter than the accessor");
    }
    return Elements{m_.buffers[static_cast<size_t>(view.buffer)].data.data() + view.byteOffset + offset, stride};
  }

  Status ReadElements(const std::string& where, int view_index, size_t offset, size_t count, int component_type,
                      int width, bool normalized, bool ints, std::vector<double>* out) const {
    const int csize = tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(component_type));
    if (csize <= 0) return Error(where + ": unknown component type " + std::to_string(component_type));
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(width);
    ASSIGN_OR_RETURN(const Elements elements, ElementBytes(where, view_index, offset, count, elem));
    const uint8_t* base = elements.base;
    const size_t stride = elements.stride;
    out->resize(count * static_cast<size_t>(width));
    for (size_t i = 0; i < count; ++i) {
      for (int c = 0; c < width; ++c) {
        const uint8_t* p = base + i * stride + static_cast<size_t>(c * csize);
        double v = 0;
        switch (component_type) {
          case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t x;
            std::memcpy(&x, p, 1);
            v = normalized && !ints ? std::max(x / 127.0, -1.0) : x;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = normalized && !ints ? p[0] / 255.0 : p[0];
            break;
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t x;
            std::memcpy(&x, p, 2);
            v = normalized && !ints ? std::max(x / 32767.0, -1.0) : x;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t x;
            std::memcpy(&x, p, 2);
            v = normalized && !ints ? x / 65535.0 : x;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t x;
            std::memcpy(&x, p, 4);
            v = x;
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            if (ints) return Error(where + ": float components where integers are required");
            float x;
            std::memcpy(&x, p, 4);
            v = x;
            break;
          }
          default:
            return Error(where + ": component type " + std::to_string(component_type) + " is not allowed");
        }
        (*out)[i * static_cast<size_t>(width) + static_cast<size_t>(c)] = v;
      }
    }
    return Status::Ok();
  }

  Status ReadNodes() {
    const size_t n = m_.nodes.size();
    rig_.nodes.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const tinygltf::Node& src = m_.nodes[i];
      rig::Node& dst = rig_.nodes[i];
      dst.name = src.name.empty() ? "#" + std::to_string(i) : src.name;
      if (src.matrix.size() == 16) {
        Eigen::Matrix4d mat;
        for (int k = 0; k < 16; ++k) mat(k % 4, k / 4) = src.matrix[static_cast<size_t>(k)];  // column-major
        dst.matrix = mat;
      } else if (!src.matrix.empty()) {
        return Error("node '" + dst.name + "': matrix has " + std::to_string(src.matrix.size()) + " values");
      }
      if (src.translation.size() == 3) dst.translation = {src.translation[0], src.translation[1], src.translation[2]};
      if (src.scale.size() == 3) dst.scale = {src.scale[0], src.scale[1], src.scale[2]};
      if (src.rotation.size() == 4)
        dst.rotation = Eigen::Quaterniond(src.rotation[3], src.rotation[0], src.rotation[1], src.rotation[2]);
      if ((!src.translation.empty() && src.translation.size() != 3) || (!src.scale.empty() && src.scale.size() != 3) ||
          (!src.rotation.empty() && src.rotation.size() != 4))
        return Error("node '" + dst.name + "': translation, rotation or scale has the wrong number of values");
      const bool finite = dst.translation.allFinite() && dst.scale.allFinite() && dst.rotation.coeffs().allFinite() &&
                          (!dst.matrix || dst.matrix->allFinite());
      if (!finite) return Error("node '" + dst.name + "': a transform value is not finite");
    }
    for (size_t i = 0; i < n; ++i) {
      for (int c : m_.nodes[i].children) {
        if (c < 0 || static_cast<size_t>(c) >= n)
          return Error("node '" + rig_.nodes[i].name + "': child " + std::to_string(c) + " does not exist");
        if (rig_.nodes[static_cast<size_t>(c)].parent >= 0 || static_cast<size_t>(c) == i)
          return Error("node " + std::to_string(c) + " has two parents (or is its own child)");
        rig_.nodes[static_cast<size_t>(c)].parent = static_cast<int>(i);
      }
    }
    return Status::Ok();
  }

  Status ReadSkins() {
    for (size_t s = 0; s < m_.skins.size(); ++s) {
      const tinygltf::Skin& src = m_.skins[s];
      rig::Skin dst;
      dst.name = src.name.empty() ? "#" + std::to_string(s) : src.name;
      for (int j : src.joints) {
        if (j < 0 || static_cast<size_t>(j) >= m_.nodes.size())
          return Error("skin '" + dst.name + "': joint node " + std::to_string(j) + " does not exist");
        dst.joints.push_back(j);
      }
      dst.inverse_bind.assign(dst.joints.size(), Eigen::Matrix4d::Identity());
      if (src.inverseBindMatrices >= 0) {
        std::vector<double> v;
        size_t count = 0;
        int width = 0;
        RETURN_IF_ERROR(ReadAccessor(src.inverseBindMatrices, "skin '" + dst.name + "' inverseBindMatrices",
                                     {TINYGLTF_TYPE_MAT4}, false, &v, &count, &width));
        if (count < dst.joints.size())
          return Error("skin '" + dst.name + "': " + std::to_string(count) + " inverse bind matrices for " +
                       std::to_string(dst.joints.size()) + " joints");
        for (size_t j = 0; j < dst.joints.size(); ++j)
          for (int k = 0; k < 16; ++k) dst.inverse_bind[j](k % 4, k / 4) = v[j * 16 + static_cast<size_t>(k)];
      }
      rig_.skins.push_back(std::move(dst));
    }
    return Status::Ok();
  }

  Status ReadScene() {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      const int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
      if (s >= static_cast<int>(m_.scenes.size())) return Error("scene " + std::to_string(s) + " does not exist");
      roots = m_.scenes[static_cast<size_t>(s)].nodes;
    } else {
      for (size_t i = 0; i < rig_.nodes.size(); ++i)
        if (rig_.nodes[i].parent < 0) roots.push_back(static_cast<int>(i));
    }
    // Depth first, a node before its children; visited marks stop a node
    // listed twice from being instanced twice.
    std::vector<char> visited(rig_.nodes.size(), 0);
    std::vector<int> stack(roots.rbegin(), roots.rend());
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      if (n < 0 || static_cast<size_t>(n) >= rig_.nodes.size())
        return Error("scene node " + std::to_string(n) + " does not exist");
      if (visited[static_cast<size_t>(n)]) continue;
      visited[static_cast<size_t>(n)] = 1;
      const tinygltf::Node& node = m_.nodes[static_cast<size_t>(n)];
      if (node.mesh >= 0) RETURN_IF_ERROR(ReadMeshInstance(n));
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) stack.push_back(*it);
    }
    return Status::Ok();
  }

  Status ReadMeshInstance(int node_index) {
    const tinygltf::Node& node = m_.nodes[static_cast<size_t>(node_index)];
    if (node.mesh >= static_cast<int>(m_.meshes.size()))
      return Error("node '" + rig_.nodes[static_cast<size_t>(node_index)].name + "': mesh " +
                   std::to_string(node.mesh) + " does not exist");
    if (node.skin >= static_cast<int>(m_.skins.size()))
      return Error("node '" + rig_.nodes[static_cast<size_t>(node_index)].name + "': skin " +
                   std::to_string(node.skin) + " does not exist");
    const tinygltf::Mesh& mesh = m_.meshes[static_cast<size_t>(node.mesh)];
    const std::string mesh_name = "mesh '" + (mesh.name.empty() ? "#" + std::to_string(node.mesh) : mesh.name) + "'";
    size_t num_targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& src = mesh.primitives[pi];
      const std::string name = mesh_name + " primitive " + std::to_string(pi);
      if (src.targets.size() != num_targets)
        return Error(name + " has " + std::to_string(src.targets.size()) + " morph targets, primitive 0 of the mesh " +
                     std::to_string(num_targets));
      if (src.mode != TINYGLTF_MODE_TRIANGLES && src.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          src.mode != TINYGLTF_MODE_TRIANGLE_FAN && src.mode != -1)
        continue;  // points and lines carry no surface
      rig::Primitive p;
      p.name = name;
      p.node = node_index;
      const auto pos = src.attributes.find("POSITION");
      if (pos == src.attributes.end()) return Error(name + ": no POSITION attribute");
      std::vector<double> v;
      size_t nv = 0;
      int width = 0;
      RETURN_IF_ERROR(ReadAccessor(pos->second, name + " POSITION", {TINYGLTF_TYPE_VEC3}, false, &v, &nv, &width));
      p.positions = Eigen::Map<Points>(v.data(), static_cast<Eigen::Index>(nv), 3);
      // Corners of the triangles in primitive order.
      std::vector<double> corners;
      if (src.indices >= 0) {
        size_t ni = 0;
        RETURN_IF_ERROR(
            ReadAccessor(src.indices, name + " indices", {TINYGLTF_TYPE_SCALAR}, true, &corners, &ni, &width));
      } else {
        corners.resize(nv);
        for (size_t i = 0; i < nv; ++i) corners[i] = static_cast<double>(i);
      }
      for (double c : corners)
        if (c >= static_cast<double>(nv))
          return Error(name + ": vertex index " + std::to_string(static_cast<uint64_t>(c)) + " out of range [0, " +
                       std::to_string(nv) + ")");
      const size_t nc = corners.size();
      auto push = [&](size_t a, size_t b, size_t c) {
        for (size_t k : {a, b, c}) p.triangles.push_back(static_cast<int32_t>(corners[k]));
      };
      if (src.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (size_t i = 0; i + 2 < nc; ++i) (i % 2 == 0) ? push(i, i + 1, i + 2) : push(i + 1, i, i + 2);
      } else if (src.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (size_t i = 1; i + 1 < nc; ++i) push(0, i, i + 1);
      } else {
        if (nc % 3 != 0) return Error(name + ": " + std::to_string(nc) + " indices is not a multiple of 3");
        for (size_t i = 0; i + 2 < nc; i += 3) push(i, i + 1, i + 2);
      }
      if (node.skin >= 0) RETURN_IF_ERROR(ReadSkinning(src, name, nv, &p));
      p.skin = node.skin;
      for (size_t t = 0; t < num_targets; ++t) {
        const auto tp = src.targets[t].find("POSITION");
        if (tp != src.targets[t].end()) {
          if (float* values = FloatsInPlace(tp->second, nv); values != nullptr) {
            p.targets.push_back(rig::MorphOffsets::Borrowing(values, static_cast<Eigen::Index>(nv)));
            borrowed_ = true;
            continue;
          }
        }
        Points offsets = Points::Zero(static_cast<Eigen::Index>(nv), 3);
        if (tp != src.targets[t].end()) {
          size_t n = 0;
          RETURN_IF_ERROR(ReadAccessor(tp->second, name + " morph target " + std::to_string(t) + " POSITION",
                                       {TINYGLTF_TYPE_VEC3}, false, &v, &n, &width));
          if (n != nv)
            return Error(name + " morph target " + std::to_string(t) + ": " + std::to_string(n) + " offsets for " +
                         std::to_string(nv) + " vertices");
          offsets = Eigen::Map<Points>(v.data(), static_cast<Eigen::Index>(nv), 3);
        }
        p.targets.emplace_back(offsets);
      }
      const std::vector<double>& w = !node.weights.empty() ? node.weights : mesh.weights;
      p.default_weights = w.empty() ? std::vector<double>(num_targets, 0.0) : w;
      if (p.default_weights.size() != num_targets)
        return Error(name + ": " + std::to_string(p.default_weights.size()) + " morph weights for " +
                     std::to_string(num_targets) + " morph targets");
      rig_.primitives.push_back(std::move(p));
    }
    return Status::Ok();
  }

  Status ReadSkinning(const tinygltf::Primitive& src, const std::string& name, size_t nv, rig::Primitive* p) const {
    int sets = 0;
    while (src.attributes.count("JOINTS_" + std::to_string(sets)) &&
           src.attributes.count("WEIGHTS_" + std::to_string(sets)))
      ++sets;
    if (sets == 0) return Error(name + ": its node has a skin, but it has no JOINTS_0 / WEIGHTS_0");
    p->influences = 4 * sets;
    p->joints.assign(nv * static_cast<size_t>(p->influences), 0);
    p->weights.assign(nv * static_cast<size_t>(p->influences), 0.0);
    std::vector<double> j, w;
    for (int s = 0; s < sets; ++s) {
      size_t nj = 0, nw = 0;
      int width = 0;
      const std::string js = "JOINTS_" + std::to_string(s), ws = "WEIGHTS_" + std::to_string(s);
      RETURN_IF_ERROR(
          ReadAccessor(src.attributes.at(js), name + " " + js, {TINYGLTF_TYPE_VEC4}, true, &j, &nj, &width));
      RETURN_IF_ERROR(
          ReadAccessor(src.attributes.at(ws), name + " " + ws, {TINYGLTF_TYPE_VEC4}, false, &w, &nw, &width));
      if (nj != nv || nw != nv)
        return Error(name + ": " + js + " / " + ws + " have " + std::to_string(nj) + " / " + std::to_string(nw) +
                     " elements for " + std::to_string(nv) + " vertices");
      for (size_t v = 0; v < nv; ++v)
        for (int k = 0; k < 4; ++k) {
          const size_t dst = v * static_cast<size_t>(p->influences) + static_cast<size_t>(4 * s + k);
          p->joints[dst] = static_cast<int>(std::min(j[v * 4 + static_cast<size_t>(k)], 1e9));
          p->weights[dst] = w[v * 4 + static_cast<size_t>(k)];
        }
    }
    for (size_t v = 0; v < nv; ++v) {
      double sum = 0;
      for (int k = 0; k < p->influences; ++k) {
        double& wk = p->weights[v * static_cast<size_t>(p->influences) + static_cast<size_t>(k)];
        if (wk < 0) return Error(name + ": vertex " + std::to_string(v) + " has a negative weight");
        sum += wk;
      }
      if (!(sum > 0)) return Error(name + ": the weights of vertex " + std::to_string(v) + " sum to zero");
      for (int k = 0; k < p->influences; ++k)
        p->weights[v * static_cast<size_t>(p->influences) + static_cast<size_t>(k)] /= sum;
    }
    return Status::Ok();
  }

  // Fills `ai` with the span and key counts of animation `index`, and with
  // `rig` non-null its channels as node tracks.
  Status ReadAnimation(int index, AssetAnimationInfo* ai, Rig* rig) const {
    const tinygltf::Animation& anim = m_.animations[static_cast<size_t>(index)];
    ai->name = anim.name.empty() ? "#" + std::to_string(index) : anim.name;
    const std::string aname = "animation '" + ai->name + "'";
    bool first = true;
    ai->channels = static_cast<int>(anim.channels.size());
    for (size_t c = 0; c < anim.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = anim.channels[c];
      const std::string where = aname + " channel " + std::to_string(c);
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(anim.samplers.size()))
        return Error(where + ": sampler " + std::to_string(ch.sampler) + " does not exist");
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(m_.nodes.size()))
        return Error(where + ": target node " + std::to_string(ch.target_node) + " does not exist");
      const tinygltf::AnimationSampler& s = anim.samplers[static_cast<size_t>(ch.sampler)];
      Track track;
      size_t nk = 0, no = 0;
      int width = 0;
      RETURN_IF_ERROR(
          ReadAccessor(s.input, where + " input", {TINYGLTF_TYPE_SCALAR}, false, &track.times, &nk, &width));
      if (nk == 0) return Error(where + ": no keys");
      ai->keys += static_cast<int64_t>(nk);
      const double lo = *std::min_element(track.times.begin(), track.times.end());
      const double hi = *std::max_element(track.times.begin(), track.times.end());
      ai->start_seconds = first ? lo : std::min(ai->start_seconds, lo);
      ai->end_seconds = first ? hi : std::max(ai->end_seconds, hi);
      first = false;
      if (rig == nullptr) continue;
      if (s.interpolation == "STEP")
        track.interpolation = Interpolation::kStep;
      else if (s.interpolation == "CUBICSPLINE")
        track.interpolation = Interpolation::kCubicSpline;
      else if (s.interpolation == "LINEAR" || s.interpolation.empty())
        track.interpolation = Interpolation::kLinear;
      else
        return Error(where + ": unknown interpolation '" + s.interpolation + "'");
      rig::Node& node = rig->nodes[static_cast<size_t>(ch.target_node)];
      Track* dst = nullptr;
      std::vector<int> types;
      if (ch.target_path == "translation") {
        dst = &node.translation_track;
        types = {TINYGLTF_TYPE_VEC3};
      } else if (ch.target_path == "rotation") {
        dst = &node.rotation_track;
        types = {TINYGLTF_TYPE_VEC4};
        track.rotation = true;
      } else if (ch.target_path == "scale") {
        dst = &node.scale_track;
        types = {TINYGLTF_TYPE_VEC3};
      } else if (ch.target_path == "weights") {
        dst = &node.weights_track;
        types = {TINYGLTF_TYPE_SCALAR};
      } else {
        return Error(where + ": unknown target path '" + ch.target_path + "'");
      }
      if (!dst->empty()) return Error(where + ": node '" + node.name + "' " + ch.target_path + " is animated twice");
      RETURN_IF_ERROR(ReadAccessor(s.output, where + " output", types, false, &track.values, &no, &width));
      const size_t per = track.interpolation == Interpolation::kCubicSpline ? 3 : 1;
      if (ch.target_path == "weights") {
        if (no % (nk * per) != 0 || no == 0)
          return Error(where + ": " + std::to_string(no) + " weights for " + std::to_string(nk) + " keys");
        width = static_cast<int>(no / (nk * per));
      } else if (no != nk * per) {
        return Error(where + ": " + std::to_string(no) + " outputs for " + std::to_string(nk) + " keys");
      }
      track.width = width;
      *dst = std::move(track);
    }
    return Status::Ok();
  }

  tinygltf::Model& m_;  // read; the buffers' pages of a borrowed target are released
  std::string file_;
  std::function<void()> release_;
  bool borrowed_ = false;  // a morph target reads its values in the model's buffers
  // The byte ranges of those targets, begin -> end.
  std::map<const unsigned char*, const unsigned char*> borrowed_ranges_;
  Rig rig_;
};

// owned: the vector `bytes` views when the caller lets it go (freed once
// tinygltf has its own copy), else nullptr.
// bin: the BIN chunk of a .glb whose JSON (`bytes`) names it as buffer 0's
// file kBinChunkUri (ReadGlbParts), else nullptr.
StatusOr<Animation> LoadAndRead(std::span<const uint8_t> bytes, const std::string& name, const std::string& base_dir,
                                bool allow_files, const AssetOptions& options, AssetInfo* info,
                                std::vector<uint8_t>* owned = nullptr, std::vector<unsigned char>* bin = nullptr) {
  RETURN_IF_ERROR(options.Validate());
  FsContext context;
  context.allow_files = allow_files;
  context.bin = bin;
  if (bin != nullptr)
    context.bin_path = base_dir + (base_dir.ends_with('/') ? "" : "/") + kBinChunkUri;  // tinygltf's JoinPath
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(SkipImage, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{FsFileExists, FsExpand, FsRead, FsWrite, &context});
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  // tinygltf's sizes are unsigned int.
  if (bytes.size() > std::numeric_limits<unsigned int>::max()) return CorruptStreamError(name + ": file too large");
  bool ok = false;
  // tinygltf throws on some input (a .glb buffer of byteLength 0 is
  // std::vector::at(0) of an empty vector): its message, as an error.
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                              static_cast<unsigned int>(bytes.size()), base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                             static_cast<unsigned int>(bytes.size()), base_dir);
  } catch (const std::exception& e) {
    return CorruptStreamError(name + ": glTF: cannot be read (" + e.what() + ")");
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ';';
    return CorruptStreamError(name + ": glTF: " + (err.empty() ? std::string("cannot be read") : err));
  }
  if (owned != nullptr) std::vector<uint8_t>().swap(*owned);  // tinygltf holds its own copy now
  // The rig copies what it needs: the buffers go before the evaluation.
  GltfReader reader(model, name, [&model] { std::vector<tinygltf::Buffer>().swap(model.buffers); });
  return reader.Read(options, info);
}

// A .glb of the common layout, its JSON chunk and then its BIN chunk, with
// buffer 0 (no uri) in that chunk: the JSON with buffer 0 named
// kBinChunkUri, and the chunk's first byteLength bytes read into a vector
// of their own, which tinygltf then takes without a copy (it copies a
// .glb's BIN chunk out of the file's bytes otherwise: at 640k x 200 a
// second 1.5 GB of fresh pages). nullopt for anything else, or anything
// wrong: the caller then reads the file whole, the way that finds and names
// every error. Each length is checked against the file's size before it is
// read or allocated.
struct GlbParts {
  std::string json;
  std::vector<unsigned char> bin;
};

std::optional<GlbParts> ReadGlbParts(const std::string& path) {
  StatusOr<SequentialFile> opened = SequentialFile::Open(path);
  if (!opened.ok()) return std::nullopt;
  SequentialFile& file = *opened;
  const uint64_t size = file.size();
  std::array<uint8_t, 20> head{};
  // tinygltf's sizes are unsigned int; LoadAndRead names a larger file.
  if (size < 28 || size > std::numeric_limits<unsigned int>::max() || !file.Read(head).ok()) return std::nullopt;
  ByteReader header(head, path);
  uint32_t version = 0, file_length = 0, json_length = 0, json_type = 0;
  if (!header.Skip(4).ok() || !header.GetU32LE(&version).ok() || !header.GetU32LE(&file_length).ok() ||
      !header.GetU32LE(&json_length).ok() || !header.GetU32LE(&json_type).ok())
    return std::nullopt;
  if (std::memcmp(head.data(), "glTF", 4) != 0 || version != 2 || file_length != size) return std::nullopt;
  // tinygltf's own checks of the chunks, so that what it would refuse goes
  // the whole-file way and gets its message.
  if (json_type != 0x4E4F534Au || json_length < 1 || json_length % 4 != 0 || json_length > size - 28)
    return std::nullopt;  // "JSON"
  GlbParts parts;
  parts.json.resize(json_length);
  std::array<uint8_t, 8> bin_head{};
  if (!file.Read({reinterpret_cast<uint8_t*>(parts.json.data()), parts.json.size()}).ok() || !file.Read(bin_head).ok())
    return std::nullopt;
  ByteReader chunk(bin_head, path);
  uint32_t bin_length = 0, bin_type = 0;
  if (!chunk.GetU32LE(&bin_length).ok() || !chunk.GetU32LE(&bin_type).ok()) return std::nullopt;
  if (bin_type != 0x004E4942u || bin_length < 4 || bin_length % 4 != 0 ||
      uint64_t{28} + json_length + bin_length != size)
    return std::nullopt;  // "BIN\0"
  nlohmann::json j = nlohmann::json::parse(parts.json, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return std::nullopt;
  const auto buffers = j.find("buffers");
  if (buffers == j.end() || !buffers->is_array() || buffers->empty() || !(*buffers)[0].is_object()) return std::nullopt;
  nlohmann::json& buffer = (*buffers)[0];
  const auto length = buffer.find("byteLength");
  if (buffer.contains("uri") || length == buffer.end() || !length->is_number_unsigned()) return std::nullopt;
  const uint64_t byte_length = length->get<uint64_t>();
  if (byte_length == 0 || byte_length > bin_length) return std::nullopt;
  // tinygltf gives a .glb's BIN chunk to every buffer without a uri, a
  // .gltf's none: the others must name theirs, and no one the chunk's name.
  for (size_t b = 1; b < buffers->size(); ++b) {
    const nlohmann::json& other = (*buffers)[b];
    const auto uri = other.is_object() ? other.find("uri") : other.end();
    if (!other.is_object() || uri == other.end() || !uri->is_string() || uri->get<std::string>().empty() ||
        uri->get<std::string>() == kBinChunkUri)
      return std::nullopt;
  }
  if (const auto images = j.find("images"); images != j.end() && images->is_array()) {
    for (const nlohmann::json& image : *images) {
      const auto uri = image.is_object() ? image.find("uri") : image.end();
      if (image.is_object() && uri != image.end() && uri->is_string() && uri->get<std::string>() == kBinChunkUri)
        return std::nullopt;
    }
  }
  buffer["uri"] = kBinChunkUri;
  try {
    parts.json = j.dump();
    parts.bin.resize(static_cast<size_t>(byte_length));
  } catch (const std::exception&) {  // a string that is not UTF-8, or no memory: the whole-file path says which
    return std::nullopt;
  }
  if (!file.Read(parts.bin).ok()) return std::nullopt;
  return parts;
}

// glTF JSON and GLB writing helpers.
void AppendNumber(std::string* s, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  s->append(buf, r.ptr);
}

template <class T>
void AppendPod(std::vector<uint8_t>* out, T v) {
  const auto bytes = std::bit_cast<std::array<uint8_t, sizeof(T)>>(v);
  out->insert(out->end(), bytes.begin(), bytes.end());
}

}  // namespace

StatusOr<Animation> ReadGltf(const std::string& path, const AssetOptions& options, AssetInfo* info) {
  std::string base = std::filesystem::path(path).parent_path().string();
  if (base.empty()) base = ".";
  if (std::optional<GlbParts> parts = ReadGlbParts(path)) {
    const std::span<const uint8_t> json(reinterpret_cast<const uint8_t*>(parts->json.data()), parts->json.size());
    return LoadAndRead(json, path, base, true, options, info, nullptr, &parts->bin);
  }
  ASSIGN_OR_RETURN(std::vector<uint8_t> bytes, ReadFileBytes(path));
  return LoadAndRead(bytes, path, base, true, options, info, &bytes);
}

StatusOr<Animation> ParseGltf(std::span<const uint8_t> bytes, const std::string& name, const AssetOptions& options,
                              AssetInfo* info) {
  return LoadAndRead(bytes, name, "", false, options, info);
}

namespace gltf_internal {

bool ReadsBinChunkApart(const std::string& path) { return ReadGlbParts(path).has_value(); }

}  // namespace gltf_internal

StatusOr<std::vector<uint8_t>> EncodeGlb(const Animation& animation, const std::string& name) {
  RETURN_IF_ERROR(animation.Validate(name));
  RETURN_IF_ERROR(animation.CheckFloat32Range(name));
  const int nf = animation.num_frames(), nv = animation.num_vertices(), nt = animation.num_triangles();
  const double fps = animation.metadata().fps;
  std::vector<uint8_t> bin;
  std::string views, accessors;
  int num_views = 0;
  auto add_view = [&](size_t offset, int target) {
    if (num_views++) views += ',';
    views += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
             ",\"byteLength\":" + std::to_string(bin.size() - offset);
    if (target) views += ",\"target\":" + std::to_string(target);
    views += '}';
    return num_views - 1;
  };
  int num_accessors = 0;
  auto add_accessor = [&](int view, int component, size_t count, const char* type, const float* mn, const float* mx,
                          int width) {
    if (num_accessors++) accessors += ',';
    accessors += "{\"bufferView\":" + std::to_string(view) + ",\"componentType\":" + std::to_string(component) +
                 ",\"count\":" + std::to_string(count) + ",\"type\":\"" + type + "\"";
    if (mn != nullptr) {
      accessors += ",\"min\":[";
      for (int c = 0; c < width; ++c) {
        if (c) accessors += ',';
        AppendNumber(&accessors, mn[c]);
      }
      accessors += "],\"max\":[";
      for (int c = 0; c < width; ++c) {
        if (c) accessors += ',';
        AppendNumber(&accessors, mx[c]);
      }
      accessors += ']';
    }
    accessors += '}';
    return num_accessors - 1;
  };
  // A block of V float32 positions (or offsets) with its min / max.
  auto add_positions = [&](auto value) {
    const size_t offset = bin.size();
    float mn[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                   std::numeric_limits<float>::max()};
    float mx[3] = {-mn[0], -mn[0], -mn[0]};
    for (int v = 0; v < nv; ++v)
      for (int c = 0; c < 3; ++c) {
        const float x = value(v, c);
        mn[c] = std::min(mn[c], x);
        mx[c] = std::max(mx[c], x);
        AppendPod(&bin, x);
      }
    return add_accessor(add_view(offset, 34962), 5126, static_cast<size_t>(nv), "VEC3", mn, mx, 3);
  };
  const int position = add_positions([&](int v, int c) { return static_cast<float>(animation.vertex(0, v)[c]); });
  int indices = -1;
  if (nt > 0) {
    const size_t offset = bin.size();
    for (int t = 0; t < nt; ++t)
      for (int c = 0; c < 3; ++c) AppendPod(&bin, static_cast<uint32_t>(animation.triangles()(t, c)));
    indices = add_accessor(add_view(offset, 34963), 5125, static_cast<size_t>(3) * nt, "SCALAR", nullptr, nullptr, 0);
  }
  std::string targets;
  for (int f = 1; f < nf; ++f) {
    // Offsets in float32 arithmetic, so base + offset is what a viewer adds.
    const int a = add_positions([&](int v, int c) {
      return static_cast<float>(animation.vertex(f, v)[c]) - static_cast<float>(animation.vertex(0, v)[c]);
    });
    targets += (f > 1 ? "," : "") + std::string("{\"POSITION\":") + std::to_string(a) + "}";
  }
  std::string json =
      "{\"asset\":{\"version\":\"2.0\",\"generator\":\"famcbench\"},\"scene\":0,"
      "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0,\"name\":\"animation\"}],"
      "\"meshes\":[{\"name\":\"animation\",\"primitives\":[{\"attributes\":{\"POSITION\":" +
      std::to_string(position) + "}";
  json += indices >= 0 ? ",\"indices\":" + std::to_string(indices) + ",\"mode\":4" : std::string(",\"mode\":0");
  if (nf > 1) json += ",\"targets\":[" + targets + "]";
  json += "}]";
  if (nf > 1) {
    json += ",\"weights\":[";
    for (int f = 1; f < nf; ++f) json += f > 1 ? ",0" : "0";
    json += "]";
  }
  json += "}]";
  if (nf > 1) {
    size_t offset = bin.size();
    for (int f = 0; f < nf; ++f) AppendPod(&bin, static_cast<float>(f / fps));
    const float t0 = 0, t1 = static_cast<float>((nf - 1) / fps);
    const int input = add_accessor(add_view(offset, 0), 5126, static_cast<size_t>(nf), "SCALAR", &t0, &t1, 1);
    offset = bin.size();
    for (int f = 0; f < nf; ++f)
      for (int k = 1; k < nf; ++k) AppendPod(&bin, static_cast<float>(k == f ? 1 : 0));
    const int output =
        add_accessor(add_view(offset, 0), 5126, static_cast<size_t>(nf) * (nf - 1), "SCALAR", nullptr, nullptr, 0);
    json +=
        ",\"animations\":[{\"name\":\"frames\",\"samplers\":[{\"input\":" + std::to_string(input) +
        ",\"output\":" + std::to_string(output) +
        ",\"interpolation\":\"LINEAR\"}],\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"weights\"}}]}]";
  }
  json += ",\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + "}],\"bufferViews\":[" + views +
          "],\"accessors\":[" + accessors + "]}";
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin.push_back(0);
  const uint64_t total = 12 + 8 + json.size() + 8 + bin.size();
  if (total > std::numeric_limits<uint32_t>::max())
    return InvalidArgumentError(name + ": the animation needs " + std::to_string(total) +
                                " bytes as .glb, more than its 4 GiB limit");
  std::vector<uint8_t> out;
  out.reserve(static_cast<size_t>(total));
  AppendPod(&out, uint32_t{0x46546C67});  // "glTF"
  AppendPod(&out, uint32_t{2});
  AppendPod(&out, static_cast<uint32_t>(total));
  AppendPod(&out, static_cast<uint32_t>(json.size()));
  AppendPod(&out, uint32_t{0x4E4F534A});  // "JSON"
  out.insert(out.end(), json.begin(), json.end());
  AppendPod(&out, static_cast<uint32_t>(bin.size()));
  AppendPod(&out, uint32_t{0x004E4942});  // "BIN\0"
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

Status WriteGlb(const Animation& animation, const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, EncodeGlb(animation, path));
  return WriteFileAtomic(path, bytes);
}

}  // namespace famc
