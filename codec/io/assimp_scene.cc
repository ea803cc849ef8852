#include "codec/io/assimp_scene.h"

#include <algorithm>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <map>

namespace famc {
namespace {

using rig::Rig;
using rig::Track;

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = m[static_cast<unsigned>(r)][static_cast<unsigned>(c)];
  return out;
}

std::string NameOf(const aiString& s, const std::string& fallback) {
  return s.length > 0 ? std::string(s.C_Str()) : fallback;
}

class AssimpConverter {
 public:
  AssimpConverter(const aiScene& scene, std::string file) : s_(scene), file_(std::move(file)) {}

  StatusOr<Animation> Convert(const AssetOptions& options, AssetInfo* info) {
    if (s_.mRootNode == nullptr) return CorruptStreamError(file_ + ": assimp: the scene has no root node");
    AddNode(s_.mRootNode, -1);
    for (size_t n = 0; n < nodes_.size(); ++n) RETURN_IF_ERROR(AddMeshes(n));
    AssetInfo local;
    AssetInfo& out = info ? *info : local;
    out.reader = "assimp " + std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
                 std::to_string(aiGetVersionPatch());
    out.nodes = static_cast<int>(rig_.nodes.size());
    out.meshes = static_cast<int>(s_.mNumMeshes);
    out.primitives = static_cast<int>(rig_.primitives.size());
    out.skins = static_cast<int>(rig_.skins.size());
    for (const auto& skin : rig_.skins) out.joints += static_cast<int>(skin.joints.size());
    for (unsigned m = 0; m < s_.mNumMeshes; ++m) {
      out.mesh_names.push_back(NameOf(s_.mMeshes[m]->mName, "#" + std::to_string(m)));
      out.morph_targets += static_cast<int>(s_.mMeshes[m]->mNumAnimMeshes);
    }
    return rig::EvaluateChosenAnimation(
        &rig_, static_cast<int>(s_.mNumAnimations),
        [this](int a, AssetAnimationInfo* ai, Rig* rig) { return ReadAnimation(static_cast<unsigned>(a), ai, rig); },
        options, file_, &out);
  }

 private:
  void AddNode(const aiNode* node, int parent) {
    // Iterative: a deep hierarchy must not exhaust the stack.
    std::vector<std::pair<const aiNode*, int>> stack = {{node, parent}};
    while (!stack.empty()) {
      const auto [n, p] = stack.back();
      stack.pop_back();
      const int index = static_cast<int>(rig_.nodes.size());
      rig::Node dst;
      dst.parent = p;
      dst.name = NameOf(n->mName, "#" + std::to_string(index));
      dst.matrix = ToEigen(n->mTransformation);
      rig_.nodes.push_back(std::move(dst));
      nodes_.push_back(n);
      by_name_.emplace(rig_.nodes.back().name, index);  // the first of equal names wins
      for (unsigned c = n->mNumChildren; c-- > 0;) stack.push_back({n->mChildren[c], index});
    }
  }

  Status AddMeshes(size_t node_index) {
    const aiNode* node = nodes_[node_index];
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const unsigned mi = node->mMeshes[k];
      if (mi >= s_.mNumMeshes)
        return CorruptStreamError(file_ + ": node '" + rig_.nodes[node_index].name + "': mesh out of range");
      const aiMesh* mesh = s_.mMeshes[mi];
      if (!(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;  // points and lines carry no surface
      rig::Primitive p;
      p.name = "mesh '" + NameOf(mesh->mName, "#" + std::to_string(mi)) + "'";
      p.node = static_cast<int>(node_index);
      p.positions.resize(mesh->mNumVertices, 3);
      for (unsigned v = 0; v < mesh->mNumVertices; ++v)
        p.positions.row(v) << mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        for (unsigned c = 0; c < 3; ++c) p.triangles.push_back(static_cast<int32_t>(face.mIndices[c]));
      }
      if (mesh->mNumBones > 0) RETURN_IF_ERROR(AddSkin(*mesh, &p));
      rig_.primitives.push_back(std::move(p));
    }
    return Status::Ok();
  }

  Status AddSkin(const aiMesh& mesh, rig::Primitive* p) {
    rig::Skin skin;
    skin.name = p->name;
    const size_t nv = mesh.mNumVertices;
    std::vector<std::vector<std::pair<int, double>>> influences(nv);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone* bone = mesh.mBones[b];
      const std::string name = NameOf(bone->mName, "");
      const auto it = by_name_.find(name);
      if (it == by_name_.end())
        return CorruptStreamError(file_ + ": " + p->name + ": bone '" + name + "' names no node of the scene");
      skin.joints.push_back(it->second);
      skin.inverse_bind.push_back(ToEigen(bone->mOffsetMatrix));
      for (unsigned w = 0; w < bone->mNumWeights; ++w) {
        const aiVertexWeight& vw = bone->mWeights[w];
        if (vw.mVertexId >= nv)
          return CorruptStreamError(file_ + ": " + p->name + ": bone '" + name + "' weights vertex " +
                                    std::to_string(vw.mVertexId) + " of " + std::to_string(nv));
        if (vw.mWeight != 0) influences[vw.mVertexId].push_back({static_cast<int>(b), vw.mWeight});
      }
    }
    size_t most = 0;
    for (const auto& v : influences) most = std::max(most, v.size());
    p->influences = static_cast<int>(std::max<size_t>(most, 1));
    p->joints.assign(nv * static_cast<size_t>(p->influences), 0);
    p->weights.assign(nv * static_cast<size_t>(p->influences), 0.0);
    for (size_t v = 0; v < nv; ++v) {
      double sum = 0;
      for (const auto& [j, w] : influences[v]) sum += w;
      if (!(sum > 0))
        return CorruptStreamError(file_ + ": " + p->name + ": the bone weights of vertex " + std::to_string(v) +
                                  " sum to zero");
      for (size_t k = 0; k < influences[v].size(); ++k) {
        p->joints[v * static_cast<size_t>(p->influences) + k] = influences[v][k].first;
        p->weights[v * static_cast<size_t>(p->influences) + k] = influences[v][k].second / sum;
      }
    }
    p->skin = static_cast<int>(rig_.skins.size());
    rig_.skins.push_back(std::move(skin));
    return Status::Ok();
  }

  template <class Key, class Get>
  static Track MakeTrack(const Key* keys, unsigned n, double tps, int width, Get get) {
    Track t;
    t.width = width;
    for (unsigned k = 0; k < n; ++k) {
      t.times.push_back(keys[k].mTime / tps);
      get(keys[k], &t.values);
    }
    return t;
  }

  Status ReadAnimation(unsigned index, AssetAnimationInfo* ai, Rig* rig) const {
    const aiAnimation* anim = s_.mAnimations[index];
    ai->name = NameOf(anim->mName, "#" + std::to_string(index));
    const std::string where = file_ + ": animation '" + ai->name + "'";
    if (anim->mNumMorphMeshChannels > 0 && rig != nullptr)
      return UnimplementedError(where +
                                ": morph-mesh channels are not evaluated by the assimp reader (read a glTF "
                                "file with the glTF reader)");
    const double tps = anim->mTicksPerSecond > 0 ? anim->mTicksPerSecond : 25.0;
    ai->channels = static_cast<int>(anim->mNumChannels + anim->mNumMorphMeshChannels);
    bool first = true;
    for (unsigned c = 0; c < anim->mNumChannels; ++c) {
      const aiNodeAnim* ch = anim->mChannels[c];
      const std::string node_name = NameOf(ch->mNodeName, "");
      const auto it = by_name_.find(node_name);
      if (it == by_name_.end())
        return CorruptStreamError(where + ": channel " + std::to_string(c) + " animates node '" + node_name +
                                  "', which the scene does not have");
      Track tr = MakeTrack(ch->mPositionKeys, ch->mNumPositionKeys, tps, 3, [](const aiVectorKey& k, auto* v) {
        v->insert(v->end(), {k.mValue.x, k.mValue.y, k.mValue.z});
      });
      Track ro = MakeTrack(ch->mRotationKeys, ch->mNumRotationKeys, tps, 4, [](const aiQuatKey& k, auto* v) {
        v->insert(v->end(), {k.mValue.x, k.mValue.y, k.mValue.z, k.mValue.w});
      });
      ro.rotation = true;
      Track sc = MakeTrack(ch->mScalingKeys, ch->mNumScalingKeys, tps, 3, [](const aiVectorKey& k, auto* v) {
        v->insert(v->end(), {k.mValue.x, k.mValue.y, k.mValue.z});
      });
      for (const Track* t : {&tr, &ro, &sc}) {
        ai->keys += static_cast<int64_t>(t->times.size());
        for (double time : t->times) {
          ai->start_seconds = first ? time : std::min(ai->start_seconds, time);
          ai->end_seconds = first ? time : std::max(ai->end_seconds, time);
          first = false;
        }
      }
      if (rig == nullptr) continue;
      rig::Node& node = rig->nodes[static_cast<size_t>(it->second)];
      if (!node.translation_track.empty() || !node.rotation_track.empty() || !node.scale_track.empty())
        return CorruptStreamError(where + ": node '" + node_name + "' is animated by two channels");
      // A channel replaces the node's transform: a component without keys
      // keeps the rest matrix's (EvaluateRig decomposes it).
      node.translation_track = std::move(tr);
      node.rotation_track = std::move(ro);
      node.scale_track = std::move(sc);
    }
    return Status::Ok();
  }

  const aiScene& s_;
  std::string file_;
  Rig rig_;
  std::vector<const aiNode*> nodes_;
  std::map<std::string, int> by_name_;
};

}  // namespace

bool AssimpReadsExtension(const std::string& extension) {
  if (extension.size() < 2) return false;
  Assimp::Importer importer;
  return importer.IsExtensionSupported(extension);
}

StatusOr<Animation> ReadAssimpScene(const std::string& path, const AssetOptions& options, AssetInfo* info) {
  RETURN_IF_ERROR(options.Validate());
  Assimp::Importer importer;
  // Points and lines go to meshes of their own (skipped); nothing that
  // reorders or merges vertices (the weld is ours).
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (scene == nullptr) {
    std::string message = importer.GetErrorString();
    if (message.empty()) message = "cannot be read";
    return CorruptStreamError(path + ": assimp: " + message);
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) return CorruptStreamError(path + ": assimp: the scene is incomplete");
  AssimpConverter converter(*scene, path);
  return converter.Convert(options, info);
}

}  // namespace famc
