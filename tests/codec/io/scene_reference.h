// Test-only slow references for the scene readers (STYLE.md lesson 10): the
// glTF 2.0 spec's formulas applied per vertex in double precision, written
// apart from codec/io/scene_rig.cc (own JSON and buffer parsing, column-major
// arrays instead of Eigen, linear key search, the textbook slerp), and the
// same for an assimp scene walked directly through assimp's own structures.
#pragma once

#include <array>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace famc::testing::reference {

using Mat = std::array<double, 16>;  // column-major: m[col * 4 + row]
using Vec = std::array<double, 4>;

inline Mat Identity() {
  Mat m{};
  for (int i = 0; i < 4; ++i) m[static_cast<size_t>(i * 5)] = 1;
  return m;
}
inline Mat Mul(const Mat& a, const Mat& b) {
  Mat c{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[static_cast<size_t>(k * 4 + row)] * b[static_cast<size_t>(col * 4 + k)];
      c[static_cast<size_t>(col * 4 + row)] = s;
    }
  return c;
}
inline Vec Apply(const Mat& m, const Vec& v) {
  Vec out{};
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 4; ++k)
      out[static_cast<size_t>(row)] += m[static_cast<size_t>(k * 4 + row)] * v[static_cast<size_t>(k)];
  return out;
}
// T · R(q) · S with q = (x, y, z, w).
inline Mat Trs(const double* t, const double* q, const double* s) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double x = q[0] / n, y = q[1] / n, z = q[2] / n, w = q[3] / n;
  const double r[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                       2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                       2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};  // columns
  Mat m = Identity();
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m[static_cast<size_t>(col * 4 + row)] = r[col * 3 + row] * s[col];
  for (int row = 0; row < 3; ++row) m[static_cast<size_t>(12 + row)] = t[row];
  return m;
}

// Textbook slerp of unit quaternions (x, y, z, w), shorter arc.
inline void Slerp(const double* a, const double* b0, double s, double* out) {
  double b[4] = {b0[0], b0[1], b0[2], b0[3]};
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (d < 0) {
    for (double& c : b) c = -c;
    d = -d;
  }
  double wa = 1 - s, wb = s;
  if (d < 0.9999999) {
    const double theta = std::acos(d);
    wa = std::sin((1 - s) * theta) / std::sin(theta);
    wb = std::sin(s * theta) / std::sin(theta);
  }
  double n = 0;
  for (int c = 0; c < 4; ++c) {
    out[c] = wa * a[c] + wb * b[c];
    n += out[c] * out[c];
  }
  for (int c = 0; c < 4; ++c) out[c] /= std::sqrt(n);
}

// ---- glTF ----------------------------------------------------------------

struct Gltf {
  nlohmann::json j;
  std::vector<std::vector<uint8_t>> buffers;
};

inline std::vector<uint8_t> DecodeBase64(const std::string& s) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char ch : s) {
    int v;
    if (ch >= 'A' && ch <= 'Z')
      v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z')
      v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9')
      v = ch - '0' + 52;
    else if (ch == '+')
      v = 62;
    else if (ch == '/')
      v = 63;
    else
      continue;
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>(acc >> bits));
    }
  }
  return out;
}

inline std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

inline Gltf LoadGltf(const std::string& path) {
  Gltf g;
  std::ifstream in(path);
  in >> g.j;
  const std::string folder = path.substr(0, path.find_last_of('/') + 1);
  for (const auto& b : g.j["buffers"]) {
    const std::string uri = b["uri"];
    const size_t comma = uri.find(',');
    if (uri.rfind("data:", 0) == 0)
      g.buffers.push_back(DecodeBase64(uri.substr(comma + 1)));
    else
      g.buffers.push_back(ReadAll(folder + uri));
  }
  return g;
}

// Accessor values as doubles, float or (normalized) unsigned integers.
inline std::vector<double> Accessor(const Gltf& g, int index) {
  const auto& a = g.j["accessors"][static_cast<size_t>(index)];
  const auto& view = g.j["bufferViews"][a["bufferView"].get<size_t>()];
  const std::vector<uint8_t>& buf = g.buffers[view["buffer"].get<size_t>()];
  const std::string type = a["type"];
  const int n = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
  const int ct = a["componentType"];
  const int size = ct == 5126 || ct == 5125 ? 4 : ct == 5123 || ct == 5122 ? 2 : 1;
  const size_t stride = view.value("byteStride", static_cast<size_t>(n * size));
  const size_t start = view.value("byteOffset", size_t{0}) + a.value("byteOffset", size_t{0});
  const bool normalized = a.value("normalized", false);
  std::vector<double> out;
  for (size_t i = 0; i < a["count"].get<size_t>(); ++i)
    for (int c = 0; c < n; ++c) {
      const uint8_t* p = buf.data() + start + i * stride + static_cast<size_t>(c * size);
      double v = 0;
      if (ct == 5126) {
        float f;
        std::memcpy(&f, p, 4);
        v = f;
      } else if (ct == 5125) {
        uint32_t u;
        std::memcpy(&u, p, 4);
        v = u;
      } else if (ct == 5123) {
        uint16_t u;
        std::memcpy(&u, p, 2);
        v = normalized ? u / 65535.0 : u;
      } else {
        v = normalized ? p[0] / 255.0 : p[0];
      }
      out.push_back(v);
    }
  return out;
}

// The value of a sampler's output at time t (width values).
inline std::vector<double> SampleGltf(const Gltf& g, const nlohmann::json& sampler, double t, size_t width) {
  const std::vector<double> in = Accessor(g, sampler["input"]);
  const std::vector<double> out = Accessor(g, sampler["output"]);
  const std::string interp = sampler.value("interpolation", std::string("LINEAR"));
  const size_t per = interp == "CUBICSPLINE" ? 3 : 1;
  auto value = [&](size_t k) { return out.data() + (k * per + (per == 3 ? 1 : 0)) * width; };
  std::vector<double> r(width);
  size_t k = 0;
  while (k + 1 < in.size() && in[k + 1] <= t) ++k;
  if (t <= in.front() || k + 1 >= in.size()) {
    const double* v = value(t <= in.front() ? 0 : in.size() - 1);
    return std::vector<double>(v, v + width);
  }
  const double s = (t - in[k]) / (in[k + 1] - in[k]);
  const double* a = value(k);
  const double* b = value(k + 1);
  if (interp == "STEP") return std::vector<double>(a, a + width);
  if (interp == "CUBICSPLINE") {
    // glTF Appendix C, with the polynomial written out in powers of s.
    const double dt = in[k + 1] - in[k];
    for (size_t c = 0; c < width; ++c) {
      const double m0 = dt * a[width + c];
      const double b_in = dt * (b - width)[c];
      r[c] = a[c] + s * m0 + s * s * (-3 * a[c] - 2 * m0 + 3 * b[c] - b_in) +
             s * s * s * (2 * a[c] + m0 - 2 * b[c] + b_in);
    }
    return r;
  }
  for (size_t c = 0; c < width; ++c) r[c] = a[c] * (1 - s) + b[c] * s;
  return r;
}

// Every vertex of every mesh node of scene 0 (depth first), frame at time t,
// without welding: x y z per vertex.
inline std::vector<double> EvaluateGltf(const Gltf& g, double t) {
  const auto& nodes = g.j["nodes"];
  std::vector<int> parent(nodes.size(), -1);
  for (size_t i = 0; i < nodes.size(); ++i)
    for (const auto& c : nodes[i].value("children", nlohmann::json::array()))
      parent[c.get<size_t>()] = static_cast<int>(i);
  const nlohmann::json anim = g.j.contains("animations") ? g.j["animations"][0] : nlohmann::json::object();
  auto channel_value = [&](size_t node, const std::string& path, size_t width, std::vector<double>* out) {
    if (anim.empty()) return false;
    for (const auto& ch : anim["channels"]) {
      if (ch["target"]["node"].get<size_t>() != node || ch["target"]["path"] != path) continue;
      const auto& sampler = anim["samplers"][ch["sampler"].get<size_t>()];
      const std::string interp = sampler.value("interpolation", std::string("LINEAR"));
      if (path == "rotation" && interp == "LINEAR") {
        const std::vector<double> in = Accessor(g, sampler["input"]);
        const std::vector<double> o = Accessor(g, sampler["output"]);
        size_t k = 0;
        while (k + 1 < in.size() && in[k + 1] <= t) ++k;
        out->assign(4, 0);
        if (t <= in.front() || k + 1 >= in.size()) {
          const size_t key = t <= in.front() ? 0 : in.size() - 1;
          std::copy_n(o.begin() + static_cast<std::ptrdiff_t>(key * 4), 4, out->begin());
        } else {
          Slerp(&o[k * 4], &o[(k + 1) * 4], (t - in[k]) / (in[k + 1] - in[k]), out->data());
        }
        return true;
      }
      *out = SampleGltf(g, sampler, t, width);
      return true;
    }
    return false;
  };
  auto local = [&](size_t n) {
    const auto& node = nodes[n];
    if (node.contains("matrix")) {
      Mat m;
      for (size_t k = 0; k < 16; ++k) m[k] = node["matrix"][k];
      return m;
    }
    std::vector<double> tr = node.value("translation", std::vector<double>{0, 0, 0});
    std::vector<double> ro = node.value("rotation", std::vector<double>{0, 0, 0, 1});
    std::vector<double> sc = node.value("scale", std::vector<double>{1, 1, 1});
    channel_value(n, "translation", 3, &tr);
    channel_value(n, "rotation", 4, &ro);
    channel_value(n, "scale", 3, &sc);
    return Trs(tr.data(), ro.data(), sc.data());
  };
  auto world = [&](size_t n) {
    Mat m = local(n);
    for (int p = parent[n]; p >= 0; p = parent[static_cast<size_t>(p)]) m = Mul(local(static_cast<size_t>(p)), m);
    return m;
  };
  std::vector<double> result;
  std::vector<size_t> stack;
  const auto& roots = g.j["scenes"][g.j.value("scene", 0)]["nodes"];
  for (size_t i = roots.size(); i-- > 0;) stack.push_back(roots[i].get<size_t>());
  while (!stack.empty()) {
    const size_t n = stack.back();
    stack.pop_back();
    const auto& node = nodes[n];
    const auto children = node.value("children", std::vector<size_t>{});
    for (size_t i = children.size(); i-- > 0;) stack.push_back(children[i]);
    if (!node.contains("mesh")) continue;
    const auto& mesh = g.j["meshes"][node["mesh"].get<size_t>()];
    for (const auto& prim : mesh["primitives"]) {
      const std::vector<double> pos = Accessor(g, prim["attributes"]["POSITION"]);
      const size_t nv = pos.size() / 3;
      std::vector<std::vector<double>> targets;
      for (const auto& tg : prim.value("targets", nlohmann::json::array()))
        targets.push_back(Accessor(g, tg["POSITION"]));
      std::vector<double> weights =
          node.value("weights", mesh.value("weights", std::vector<double>(targets.size(), 0.0)));
      channel_value(n, "weights", targets.size(), &weights);
      std::vector<double> joints, jw;
      std::vector<Mat> joint_matrix;
      if (node.contains("skin")) {
        const auto& skin = g.j["skins"][node["skin"].get<size_t>()];
        joints = Accessor(g, prim["attributes"]["JOINTS_0"]);
        jw = Accessor(g, prim["attributes"]["WEIGHTS_0"]);
        const std::vector<double> ibm = Accessor(g, skin["inverseBindMatrices"]);
        for (size_t j = 0; j < skin["joints"].size(); ++j) {
          Mat inv;
          std::copy_n(ibm.begin() + static_cast<std::ptrdiff_t>(j * 16), 16, inv.begin());
          joint_matrix.push_back(Mul(world(skin["joints"][j].get<size_t>()), inv));
        }
      }
      const Mat node_world = world(n);
      for (size_t v = 0; v < nv; ++v) {
        Vec p = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1};
        for (size_t i = 0; i < targets.size(); ++i)
          for (int c = 0; c < 3; ++c)
            p[static_cast<size_t>(c)] += weights[i] * targets[i][3 * v + static_cast<size_t>(c)];
        Vec q{};
        if (joint_matrix.empty()) {
          q = Apply(node_world, p);
        } else {
          double sum = 0;
          for (int k = 0; k < 4; ++k) sum += jw[4 * v + static_cast<size_t>(k)];
          for (int k = 0; k < 4; ++k) {
            const Vec r = Apply(joint_matrix[static_cast<size_t>(joints[4 * v + static_cast<size_t>(k)])], p);
            for (int c = 0; c < 3; ++c)
              q[static_cast<size_t>(c)] += jw[4 * v + static_cast<size_t>(k)] / sum * r[static_cast<size_t>(c)];
          }
        }
        result.insert(result.end(), {q[0], q[1], q[2]});
      }
    }
  }
  return result;
}

// ---- assimp ----------------------------------------------------------------

inline Mat FromAssimp(const aiMatrix4x4& m) {
  Mat out;
  for (unsigned r = 0; r < 4; ++r)
    for (unsigned c = 0; c < 4; ++c) out[c * 4 + r] = m[r][c];
  return out;
}

// Key interpolation by linear search: `get(k, out)` gives key k's value.
template <class Key, class Get>
void AssimpKey(const Key* keys, unsigned n, double ticks, int width, bool rotation, Get get, double* out) {
  unsigned k = 0;
  while (k + 1 < n && keys[k + 1].mTime <= ticks) ++k;
  double a[4], b[4];
  get(keys[k], a);
  if (ticks <= keys[0].mTime || k + 1 >= n) {
    get(keys[ticks <= keys[0].mTime ? 0 : n - 1], out);
    return;
  }
  get(keys[k + 1], b);
  const double s = (ticks - keys[k].mTime) / (keys[k + 1].mTime - keys[k].mTime);
  if (rotation) {
    Slerp(a, b, s, out);
    return;
  }
  for (int c = 0; c < width; ++c) out[c] = a[c] * (1 - s) + b[c] * s;
}

// Every vertex of every triangle mesh of the scene (nodes depth first),
// skinned by the scene's animation `anim` at `seconds`.
inline std::vector<double> EvaluateAssimp(const aiScene& scene, unsigned anim, double seconds) {
  const aiAnimation* a = scene.mAnimations[anim];
  const double ticks = seconds * (a->mTicksPerSecond > 0 ? a->mTicksPerSecond : 25.0);
  auto local = [&](const aiNode* n) {
    for (unsigned c = 0; c < a->mNumChannels; ++c) {
      const aiNodeAnim* ch = a->mChannels[c];
      if (std::string(ch->mNodeName.C_Str()) != n->mName.C_Str()) continue;
      double t[3], q[4], s[3];
      auto vec = [](const aiVectorKey& k, double* o) { o[0] = k.mValue.x, o[1] = k.mValue.y, o[2] = k.mValue.z; };
      auto quat = [](const aiQuatKey& k, double* o) {
        o[0] = k.mValue.x, o[1] = k.mValue.y, o[2] = k.mValue.z, o[3] = k.mValue.w;
      };
      AssimpKey(ch->mPositionKeys, ch->mNumPositionKeys, ticks, 3, false, vec, t);
      AssimpKey(ch->mRotationKeys, ch->mNumRotationKeys, ticks, 4, true, quat, q);
      AssimpKey(ch->mScalingKeys, ch->mNumScalingKeys, ticks, 3, false, vec, s);
      return Trs(t, q, s);
    }
    return FromAssimp(n->mTransformation);
  };
  auto world = [&](const aiNode* n) {
    Mat m = local(n);
    for (const aiNode* p = n->mParent; p != nullptr; p = p->mParent) m = Mul(local(p), m);
    return m;
  };
  std::vector<double> result;
  std::vector<const aiNode*> stack = {scene.mRootNode};
  while (!stack.empty()) {
    const aiNode* n = stack.back();
    stack.pop_back();
    for (unsigned c = n->mNumChildren; c-- > 0;) stack.push_back(n->mChildren[c]);
    for (unsigned k = 0; k < n->mNumMeshes; ++k) {
      const aiMesh* mesh = scene.mMeshes[n->mMeshes[k]];
      if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      std::vector<Mat> bone_matrix;
      for (unsigned b = 0; b < mesh->mNumBones; ++b)
        bone_matrix.push_back(
            Mul(world(scene.mRootNode->FindNode(mesh->mBones[b]->mName)), FromAssimp(mesh->mBones[b]->mOffsetMatrix)));
      const Mat node_world = world(n);
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const Vec p = {mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z, 1};
        Vec q{};
        if (mesh->mNumBones == 0) {
          q = Apply(node_world, p);
        } else {
          double sum = 0;
          for (unsigned b = 0; b < mesh->mNumBones; ++b)
            for (unsigned w = 0; w < mesh->mBones[b]->mNumWeights; ++w)
              if (mesh->mBones[b]->mWeights[w].mVertexId == v) {
                const double wt = mesh->mBones[b]->mWeights[w].mWeight;
                const Vec r = Apply(bone_matrix[b], p);
                for (int c = 0; c < 3; ++c) q[static_cast<size_t>(c)] += wt * r[static_cast<size_t>(c)];
                sum += wt;
              }
          for (int c = 0; c < 3; ++c) q[static_cast<size_t>(c)] /= sum;
        }
        result.insert(result.end(), {q[0], q[1], q[2]});
      }
    }
  }
  return result;
}

}  // namespace famc::testing::reference
