#include "io/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/regular_file.h"
#include "core/status.h"

namespace guidesim {
namespace {

// Position key for exact welding: the bit patterns, with -0 made +0 (the same point).
struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
std::uint64_t Bits(double d) {
  d += 0.0;  // -0 -> +0
  std::uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
PositionKey KeyOf(const Vec3& p) { return {Bits(p.x()), Bits(p.y()), Bits(p.z())}; }
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= (k.y + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2)) * 0xC2B2AE3D27D4EB4Full;
    h ^= (k.z + 0x165667B19E3779F9ull + (h << 6) + (h >> 2)) * 0x9E3779B97F4A7C15ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
std::string Point(double x, double y, double z) {
  return "[" + Num(x) + ", " + Num(y) + ", " + Num(z) + "]";
}

// ---- Reading files: regular files only, bounded, never blocking -------------------------

// Reads the regular file at `path` (at most kMaxMeshFileBytes) into `bytes`, or returns why
// not (core/regular_file.h: a FIFO, a device or a directory is refused without a read).
Status ReadMeshInput(const std::string& path, std::string* bytes) {
  return ReadRegularFile(path, static_cast<std::uint64_t>(kMaxMeshFileBytes), bytes);
}

// The files assimp opens beside the mesh (glTF buffers, OBJ materials): regular files only,
// within the size limit, read whole into memory; names resolve against `base_dir`. With no
// base folder (meshes from memory) nothing is opened. The first refusal is kept for the error.
class GuardedIOSystem : public Assimp::IOSystem {
 public:
  explicit GuardedIOSystem(std::string base_dir) : base_dir_(std::move(base_dir)) {}

  bool Exists(const char* file) const override {
    if (base_dir_.empty()) return false;
    std::error_code ec;
    return std::filesystem::exists(Resolve(file), ec);
  }
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (mode == nullptr || std::strchr(mode, 'w') != nullptr || std::strchr(mode, 'a') != nullptr) {
      return nullptr;  // read only
    }
    if (base_dir_.empty()) {
      Refuse(file, "files beside a mesh read from memory are not opened");
      return nullptr;
    }
    std::string bytes;
    if (Status s = ReadMeshInput(Resolve(file), &bytes); !s.ok()) {
      Refuse(file, s.message());
      return nullptr;
    }
    auto* data = new uint8_t[bytes.size() + 1];
    std::memcpy(data, bytes.data(), bytes.size());
    return new Assimp::MemoryIOStream(data, bytes.size(), /*own=*/true);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  const std::string& refusal() const { return refusal_; }

 private:
  std::string Resolve(const char* file) const {
    const std::filesystem::path p(file);
    return p.is_absolute() ? p.string() : (std::filesystem::path(base_dir_) / p).string();
  }
  void Refuse(const char* file, const std::string& why) {
    if (refusal_.empty()) refusal_ = "'" + std::string(file) + "': " + why;
  }
  std::string base_dir_;
  std::string refusal_;
};

// ---- Pre-scan: bounded nesting before assimp (whose glTF and XML readers recurse) --------

std::uint32_t ReadU32(const std::string& b, size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}

// The JSON text of a glTF (.gltf text, or the JSON chunk of a .glb), or nothing when the
// bytes are neither (other formats).
bool GltfJson(const std::string& bytes, std::string_view* json) {
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    const std::uint32_t version = ReadU32(bytes, 4);
    // v2: chunk length at 12, type 'JSON' at 16; v1: content length at 12, format 0 at 16.
    const std::uint64_t length = ReadU32(bytes, 12);
    const std::uint32_t type = ReadU32(bytes, 16);
    if ((version == 2 && type == 0x4E4F534Au) || (version == 1 && type == 0)) {
      *json = std::string_view(bytes).substr(20, static_cast<size_t>(length));
      return true;
    }
    *json = std::string_view(bytes).substr(20);  // malformed header: scan what follows
    return true;
  }
  size_t i = 0;
  if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < bytes.size() && (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\n' || bytes[i] == '\r')) {
    ++i;
  }
  if (i < bytes.size() && bytes[i] == '{') {
    *json = std::string_view(bytes).substr(i);
    return true;
  }
  return false;
}

// Deepest nesting of arrays and objects in JSON text (strings skipped), in one pass.
int JsonNesting(std::string_view json) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      deepest = std::max(deepest, ++depth);
    } else if (c == '}' || c == ']') {
      depth = std::max(depth - 1, 0);
    }
  }
  return deepest;
}

// Collects the glTF node graph (top-level "nodes": an array in glTF 2, an object of named
// nodes in glTF 1) from SAX events, without building the document.
class NodeGraphSax : public nlohmann::json_sax<nlohmann::json> {
 public:
  std::vector<std::vector<long long>> children;        // per node, child indices (glTF 2)
  std::vector<std::vector<std::string>> child_names;   // per node, child names (glTF 1)
  std::map<std::string, long long> index_of_name;      // glTF 1
  bool too_many = false;
  long long count = 0;  // nodes seen

  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t v) override {
    if (in_children_ && depth_ == 4 && !too_many) children.back().push_back(v);
    return Value();
  }
  bool number_unsigned(number_unsigned_t v) override {
    if (in_children_ && depth_ == 4 && !too_many) {
      children.back().push_back(v > 0x7fffffffffffffffull ? -1 : static_cast<long long>(v));
    }
    return Value();
  }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t& v) override {
    if (in_children_ && depth_ == 4 && !too_many) child_names.back().push_back(v);
    return Value();
  }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override {
    Open(/*is_object=*/true);
    if (in_nodes_ && depth_ == 3) return NewNode();
    return true;
  }
  bool start_array(std::size_t) override {
    Open(/*is_object=*/false);
    if (in_nodes_ && depth_ == 4 && pending_children_) in_children_ = true;
    pending_children_ = false;
    return true;
  }
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }
  bool key(string_t& k) override {
    pending_nodes_ = depth_ == 1 && k == "nodes";
    pending_children_ = in_nodes_ && depth_ == 3 && k == "children";
    if (in_nodes_ && depth_ == 2 && !nodes_array_) pending_name_ = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // assimp reports syntax errors in its own words
  }

 private:
  bool Value() {
    pending_nodes_ = pending_children_ = false;
    return true;
  }
  void Open(bool is_object) {
    ++depth_;
    if (depth_ == 2 && pending_nodes_) {
      in_nodes_ = true;
      nodes_array_ = !is_object;  // glTF 2: an array; glTF 1: an object of named nodes
    }
    pending_nodes_ = false;
  }
  bool Close() {
    if (depth_ == 4) in_children_ = false;
    if (depth_ == 2) in_nodes_ = false;
    --depth_;
    pending_nodes_ = pending_children_ = false;
    return true;
  }
  bool NewNode() {
    ++count;
    if (count > kMaxMeshNodes) {  // counted on, no longer kept
      too_many = true;
      return true;
    }
    children.emplace_back();
    child_names.emplace_back();
    if (!nodes_array_) index_of_name.emplace(pending_name_, static_cast<long long>(children.size()) - 1);
    return true;
  }
  int depth_ = 0;
  bool pending_nodes_ = false, in_nodes_ = false, nodes_array_ = true;
  bool pending_children_ = false, in_children_ = false;
  std::string pending_name_;
};

// Deepest nesting of elements in XML text (Collada and the other XML formats, whose readers
// in assimp recurse on it), in one pass: comments, CDATA, declarations and quoted attribute
// values are skipped; self-closing tags do not nest.
int XmlNesting(std::string_view xml) {
  int depth = 0, deepest = 0;
  auto skip_past = [&xml](size_t from, std::string_view end) {
    const size_t at = xml.find(end, from);
    return at == std::string_view::npos ? xml.size() : at + end.size();
  };
  for (size_t i = 0; i < xml.size();) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skip_past(i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skip_past(i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      depth = std::max(depth - 1, 0);
      i = skip_past(i + 2, ">");
    } else {
      size_t j = i + 1;
      char quote = 0;
      for (; j < xml.size(); ++j) {
        if (quote != 0) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      if (j >= xml.size() || xml[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j + 1;
    }
  }
  return deepest;
}

// A binary glTF's lengths (its header's total, every chunk's) must stay inside the file:
// assimp allocates what a chunk header says before it reads (a forged length of 4 GB in a
// 1.6 KB file made it take 4.6 GB and a minute; found by the mesh fuzzer).
Status GlbLayout(const std::string& bytes) {
  if (bytes.size() < 12 || bytes.compare(0, 4, "glTF") != 0) return OkStatus();
  const std::uint64_t size = bytes.size();
  const std::uint64_t total = ReadU32(bytes, 8);
  auto past_end = [&](const char* what, std::uint64_t n) {
    return "has a binary glTF " + std::string(what) + " of " + std::to_string(n) +
           " bytes that runs past the end of the file (" + std::to_string(size) + " bytes)";
  };
  if (total > size) return Status::Error(past_end("length", total));
  if (ReadU32(bytes, 4) == 1) {  // glTF 1: one content chunk after a 20-byte header
    if (size >= 20 && 20 + std::uint64_t{ReadU32(bytes, 12)} > total) {
      return Status::Error(past_end("content", ReadU32(bytes, 12)));
    }
    return OkStatus();
  }
  for (std::uint64_t at = 12; at + 8 <= total;) {  // glTF 2: chunks of (length, type, data)
    const std::uint64_t length = ReadU32(bytes, static_cast<size_t>(at));
    if (at + 8 + length > total) return Status::Error(past_end("chunk", length));
    at += 8 + length;
  }
  return OkStatus();
}

// Refuses XML nested too deep; a glTF whose JSON nests too deep, which has too many nodes, or
// whose node tree is too deep or has a cycle. Other bytes pass (assimp reports its own
// errors).
Status Prescan(const std::string& bytes) {
  size_t first = 0;
  if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) first = 3;
  while (first < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[first]))) ++first;
  // Text only (no NUL byte): a binary STL's free-form header may start with '<' or '{'.
  const bool text = std::memchr(bytes.data(), 0, bytes.size()) == nullptr;
  if (text && first < bytes.size() && bytes[first] == '<') {
    const int nesting = XmlNesting(std::string_view(bytes).substr(first));
    if (nesting > kMaxMeshNesting) {
      return Status::Error("has its XML nested " + std::to_string(nesting) +
                           " elements deep (the limit is " + std::to_string(kMaxMeshNesting) + ")");
    }
    return OkStatus();
  }
  if (Status s = GlbLayout(bytes); !s.ok()) return s;
  std::string_view json;
  if (!GltfJson(bytes, &json)) return OkStatus();
  if (!text && bytes.compare(0, 4, "glTF") != 0) return OkStatus();
  const int nesting = JsonNesting(json);
  if (nesting > kMaxMeshNesting) {
    return Status::Error("has its glTF JSON nested " + std::to_string(nesting) +
                         " levels deep (the limit is " + std::to_string(kMaxMeshNesting) + ")");
  }
  NodeGraphSax sax;
  nlohmann::json::sax_parse(json.begin(), json.end(), &sax, nlohmann::json::input_format_t::json,
                            /*strict=*/false);
  if (sax.too_many) {
    return Status::Error("has too many scene-graph nodes (" + std::to_string(sax.count) +
                         "; the limit is " + std::to_string(kMaxMeshNodes) + ")");
  }
  const long long n = static_cast<long long>(sax.children.size());
  for (long long v = 0; v < n; ++v) {
    for (const std::string& name : sax.child_names[static_cast<size_t>(v)]) {
      auto it = sax.index_of_name.find(name);
      if (it != sax.index_of_name.end()) sax.children[static_cast<size_t>(v)].push_back(it->second);
    }
  }
  // Longest chain of nodes (iterative depth-first search; a node on the current path again is
  // a cycle).
  std::vector<int> depth(static_cast<size_t>(n), 0);
  std::vector<char> state(static_cast<size_t>(n), 0);  // 0 new, 1 on the path, 2 done
  std::vector<std::pair<long long, size_t>> stack;
  int deepest = 0;
  for (long long root = 0; root < n; ++root) {
    if (state[static_cast<size_t>(root)] != 0) continue;
    stack.emplace_back(root, 0);
    state[static_cast<size_t>(root)] = 1;
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      const auto& kids = sax.children[static_cast<size_t>(v)];
      if (next < kids.size()) {
        const long long c = kids[next++];
        if (c < 0 || c >= n) continue;  // assimp reports bad indices
        if (state[static_cast<size_t>(c)] == 1) {
          return Status::Error("has a scene-graph node that is its own ancestor (node " +
                               std::to_string(c) + ")");
        }
        if (state[static_cast<size_t>(c)] == 0) {
          state[static_cast<size_t>(c)] = 1;
          stack.emplace_back(c, 0);
        }
        continue;
      }
      int d = 0;
      for (long long c : kids) {
        if (c >= 0 && c < n) d = std::max(d, depth[static_cast<size_t>(c)]);
      }
      depth[static_cast<size_t>(v)] = d + 1;
      deepest = std::max(deepest, d + 1);
      state[static_cast<size_t>(v)] = 2;
      stack.pop_back();
    }
  }
  if (deepest > kMaxMeshNodeDepth) {
    return Status::Error("has its scene graph nested " + std::to_string(deepest) +
                         " nodes deep (the limit is " + std::to_string(kMaxMeshNodeDepth) + ")");
  }
  return OkStatus();
}

// ---- From assimp's scene to ours ----------------------------------------------------------

// Checks what the importer gave before any post-processing touches it: every face index in
// range, every coordinate used finite, the node tree (walked iteratively) within the depth and
// node limits with valid mesh references, and the triangle count over all instances within
// the limit. `tris_of_mesh`: triangles each mesh gives once triangulated.
Status ValidateScene(const aiScene& scene, std::vector<unsigned long long>* tris_of_mesh) {
  tris_of_mesh->assign(scene.mNumMeshes, 0);
  if (scene.mNumMeshes > 0 && scene.mMeshes == nullptr)
    return Status::Error("has a broken mesh list");
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* mesh = scene.mMeshes[m];
    if (mesh == nullptr) return Status::Error("has a broken mesh list");
    if (mesh->mNumFaces > 0 && mesh->mFaces == nullptr)
      return Status::Error("has a broken face list");
    if (mesh->mNumVertices > 0 && mesh->mVertices == nullptr)
      return Status::Error("has a broken vertex list");
    unsigned long long tris = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices > 0 && face.mIndices == nullptr)
        return Status::Error("has a broken face");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        const unsigned i = face.mIndices[k];
        if (i >= mesh->mNumVertices) {
          // Shown as the file wrote it: a negative index wraps to a large unsigned one.
          const long long shown = i > 0x7fffffffu ? static_cast<long long>(i) - (1ll << 32) : i;
          return Status::Error("has a face that uses vertex " + std::to_string(shown) +
                               ", out of range (face " + std::to_string(f) + " of mesh " +
                               std::to_string(m) + ", which has " +
                               std::to_string(mesh->mNumVertices) + " vertices)");
        }
        const aiVector3D& p = mesh->mVertices[i];
        if (face.mNumIndices >= 3 &&  // points and lines are dropped anyway
            (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))) {
          return Status::Error("has a vertex with a coordinate that is not a finite number (" +
                               Point(p.x, p.y, p.z) + ")");
        }
      }
      if (face.mNumIndices >= 3) tris += face.mNumIndices - 2;
    }
    (*tris_of_mesh)[m] = tris;
  }
  if (scene.mRootNode == nullptr) return Status::Error("has no scene graph");
  unsigned long long total = 0;
  long long nodes = 0;
  std::vector<std::pair<const aiNode*, int>> stack{{scene.mRootNode, 1}};
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    if (++nodes > kMaxMeshNodes) {
      return Status::Error("has too many scene-graph nodes (more than " +
                           std::to_string(kMaxMeshNodes) + "; the limit is " +
                           std::to_string(kMaxMeshNodes) + ")");
    }
    if (depth > kMaxMeshNodeDepth) {
      return Status::Error("has its scene graph nested more than " +
                           std::to_string(kMaxMeshNodeDepth) + " nodes deep (the limit is " +
                           std::to_string(kMaxMeshNodeDepth) + ")");
    }
    if (node->mNumMeshes > 0 && node->mMeshes == nullptr) return Status::Error("has a broken node");
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const unsigned m = node->mMeshes[k];
      if (m >= scene.mNumMeshes) {
        return Status::Error("has a node that uses mesh " + std::to_string(m) +
                             ", out of range (the file has " + std::to_string(scene.mNumMeshes) +
                             ")");
      }
      total += (*tris_of_mesh)[m];
      if (total > static_cast<unsigned long long>(kMaxMeshTriangles)) {
        // Instances can multiply a small file's triangles: stop counting at the limit.
        return Status::Error("has too many triangles (more than " +
                             std::to_string(kMaxMeshTriangles) +
                             " once triangulated, counting every instance; the limit is " +
                             std::to_string(kMaxMeshTriangles) + ")");
      }
    }
    if (node->mNumChildren > 0 && node->mChildren == nullptr)
      return Status::Error("has a broken node");
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      if (node->mChildren[c] == nullptr) return Status::Error("has a broken node");
      stack.emplace_back(node->mChildren[c], depth + 1);
    }
  }
  return OkStatus();
}

// Replaces every polygon with more than kMaxEarClippedPolygon corners by a triangle fan
// (assimp's ear clipping is quadratic in the corners), so that its triangulation stays linear.
// Also sets each mesh's primitive types from its faces (assimp's triangulation asserts that
// they are right).
void FanLargePolygons(aiScene* scene) {
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* mesh = scene->mMeshes[m];
    struct SetTypes {
      aiMesh* mesh;
      ~SetTypes() {
        unsigned types = 0;
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
          const unsigned n = mesh->mFaces[f].mNumIndices;
          if (n == 0) continue;
          types |= n == 1   ? aiPrimitiveType_POINT
                   : n == 2 ? aiPrimitiveType_LINE
                   : n == 3 ? aiPrimitiveType_TRIANGLE
                            : aiPrimitiveType_POLYGON;
        }
        mesh->mPrimitiveTypes = types;
      }
    } set_types{mesh};
    unsigned long long count = 0;
    bool any = false;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const unsigned n = mesh->mFaces[f].mNumIndices;
      if (n > static_cast<unsigned>(kMaxEarClippedPolygon)) {
        count += n - 2;
        any = true;
      } else {
        count += 1;
      }
    }
    if (!any) continue;
    auto* faces = new aiFace[count];
    size_t out = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices > static_cast<unsigned>(kMaxEarClippedPolygon)) {
        for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
          aiFace& t = faces[out++];
          t.mNumIndices = 3;
          t.mIndices = new unsigned[3]{face.mIndices[0], face.mIndices[k], face.mIndices[k + 1]};
        }
      } else {
        faces[out].mNumIndices = face.mNumIndices;
        faces[out].mIndices = face.mIndices;
        ++out;
        face.mNumIndices = 0;
        face.mIndices = nullptr;
      }
    }
    delete[] mesh->mFaces;
    mesh->mFaces = faces;
    mesh->mNumFaces = static_cast<unsigned>(count);
  }
}

// Every triangle of every node's meshes, with the node transforms applied (iterative walk).
// Only the vertices the triangles use are copied, once per instance: a mesh's unused vertices
// (points, lines) cannot multiply with its instances.
void CollectTriangles(const aiScene& scene, TriMesh* out) {
  struct Used {
    std::vector<unsigned> vertices;        // used vertex indices, in order
    std::vector<std::array<int, 3>> tris;  // over positions in `vertices`
  };
  std::vector<Used> used(scene.mNumMeshes);
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    std::vector<int> slot(mesh.mNumVertices, -1);
    used[m].vertices.reserve(mesh.mNumVertices);
    used[m].tris.reserve(mesh.mNumFaces);
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      std::array<int, 3> t{};
      for (int k = 0; k < 3; ++k) {
        int& s = slot[face.mIndices[k]];
        if (s < 0) {
          s = static_cast<int>(used[m].vertices.size());
          used[m].vertices.push_back(face.mIndices[k]);
        }
        t[static_cast<size_t>(k)] = s;
      }
      used[m].tris.push_back(t);
    }
  }
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene.mRootNode, aiMatrix4x4()}};
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    const aiMatrix4x4 transform = parent * node->mTransformation;
    const bool mirrored = transform.Determinant() < 0;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const aiMesh& mesh = *scene.mMeshes[node->mMeshes[k]];
      const Used& u = used[node->mMeshes[k]];
      const int base = static_cast<int>(out->vertices.size());
      for (unsigned v : u.vertices) {
        const aiVector3D p = transform * mesh.mVertices[v];
        out->vertices.emplace_back(p.x, p.y, p.z);
      }
      for (const auto& t : u.tris) {
        std::array<int, 3> w{base + t[0], base + t[1], base + t[2]};
        if (mirrored) std::swap(w[1], w[2]);
        out->triangles.push_back(w);
      }
    }
    // Children pushed last first: visited in file order, as a recursive walk would.
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      stack.emplace_back(node->mChildren[c], transform);
    }
  }
}

std::string AssimpError(const Assimp::Importer& importer, const GuardedIOSystem* io) {
  std::string reason = importer.GetErrorString();
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  if (io != nullptr && !io->refusal().empty()) {
    reason += std::string(reason.empty() ? "" : "; ") + "cannot read " + io->refusal();
  }
  return "cannot be read as a mesh" + (reason.empty() ? std::string() : " (" + reason + ")");
}

std::string Extension(const std::string& name) {
  std::string ext = name;
  if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext.size() > 16 || ext.find_first_of("/\\") != std::string::npos) ext.clear();
  return ext;
}

// The common path: bytes -> checks -> assimp (no post-processing) -> validation ->
// triangulation -> our mesh. `base_dir`: where files beside the mesh are looked for ("" for
// none).
Status ReadMeshBytes(const std::string& bytes, const std::string& extension,
                     const std::string& base_dir, const Vec3& scale, TriMesh* out) {
  *out = TriMesh{};
  if (bytes.empty()) return Status::Error("cannot be read as a mesh (the file is empty)");
  if (static_cast<long long>(bytes.size()) > kMaxMeshFileBytes) {
    return Status::Error(
        "cannot be read as a mesh (" +
        TooLargeReason(bytes.size(), static_cast<std::uint64_t>(kMaxMeshFileBytes)) + ")");
  }
  if (Status s = Prescan(bytes); !s.ok()) return s;
  // assimp's PLY reader loops forever on a header that never ends (an end_header line).
  if ((bytes.compare(0, 3, "ply") == 0 || bytes.compare(0, 3, "PLY") == 0) &&
      bytes.find("\nend_header") == std::string::npos &&
      bytes.find("\rend_header") == std::string::npos) {
    return Status::Error("cannot be read as a mesh (its PLY header has no end_header line)");
  }

  Assimp::Importer importer;
  auto* io = new GuardedIOSystem(base_dir);
  importer.SetIOHandler(io);  // owned by the importer
  // No post-processing on import: assimp's steps trust the indices (an out-of-range face index
  // crashes them), so the scene is validated first.
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, Extension(extension).c_str());
  if (scene == nullptr) return Status::Error(AssimpError(importer, io));
  std::vector<unsigned long long> tris_of_mesh;
  if (Status s = ValidateScene(*scene, &tris_of_mesh); !s.ok()) return s;
  FanLargePolygons(const_cast<aiScene*>(scene));  // the importer's own scene, ours to change
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr)
    return Status::Error(AssimpError(importer, io));

  TriMesh raw;
  CollectTriangles(*scene, &raw);
  for (Vec3& v : raw.vertices) v = v.cwiseProduct(scale);
  // A negative scale component mirrors the mesh too.
  if (scale.x() * scale.y() * scale.z() < 0) FlipTriangles(&raw);
  *out = WeldVertices(raw);
  // Node transforms and the scale can take finite file coordinates out of range.
  // (The message is made before *out is cleared: `v` lives in it.)
  for (const Vec3& v : out->vertices) {
    std::string why;
    if (!v.allFinite()) {
      why = "has a vertex with a coordinate that is not a finite number once its node "
            "transforms and scale are applied (" + Point(v.x(), v.y(), v.z()) + ")";
    } else if (v.cwiseAbs().maxCoeff() > kMaxMeshCoordinate) {
      why = "has a vertex too far from its origin (" + Point(v.x(), v.y(), v.z()) +
            " m after scale; the limit is " + Num(kMaxMeshCoordinate) + " m on each axis)";
    }
    if (!why.empty()) {
      *out = TriMesh{};
      return Status::Error(why);
    }
  }
  if (out->triangles.empty()) return Status::Error("has no triangles");
  return OkStatus();
}

// A FILE* that collects what qhull writes (its error messages).
class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&data_, &size_)) {}
  ~MemoryStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(data_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  FILE* file() const { return file_; }
  std::string Text() {
    if (file_ == nullptr) return "";
    std::fflush(file_);
    return data_ == nullptr ? std::string() : std::string(data_, size_);
  }

 private:
  char* data_ = nullptr;
  size_t size_ = 0;
  FILE* file_ = nullptr;
};

// The first line of qhull's message, without its "QH6154 Qhull precision error: " style tag.
std::string FirstLine(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
  return line;
}

}  // namespace

Status ReadMeshFile(const std::string& path, const Vec3& scale, TriMesh* out) {
  *out = TriMesh{};
  std::string bytes;
  if (Status s = ReadMeshInput(path, &bytes); !s.ok()) {
    return Status::Error("cannot be read as a mesh (" + s.message() + ")");
  }
  const std::filesystem::path p(path);
  std::string base = p.parent_path().string();
  if (base.empty()) base = ".";
  return ReadMeshBytes(bytes, p.extension().string(), base, scale, out);
}

Status ReadMeshFromMemory(const std::string& bytes, const std::string& extension, const Vec3& scale,
                          TriMesh* out) {
  return ReadMeshBytes(bytes, extension, /*base_dir=*/"", scale, out);
}

TriMesh WeldVertices(const TriMesh& mesh) {
  TriMesh out;
  // Open addressing over the welded vertices (linear time; the order of the output is the
  // order of first use, so the table's layout never shows).
  size_t capacity = 16;
  while (capacity < 2 * mesh.vertices.size()) capacity *= 2;
  std::vector<int> table(capacity, -1);  // index into out.vertices
  std::vector<PositionKey> keys;         // per out vertex
  keys.reserve(mesh.vertices.size());
  out.vertices.reserve(mesh.vertices.size());
  std::vector<int> remap(mesh.vertices.size(), -1);
  auto map_vertex = [&](int i) {
    if (remap[i] >= 0) return remap[i];
    const PositionKey key = KeyOf(mesh.vertices[i]);
    size_t slot = PositionHash{}(key) & (capacity - 1);
    while (table[slot] >= 0 && !(keys[static_cast<size_t>(table[slot])] == key)) {
      slot = (slot + 1) & (capacity - 1);
    }
    if (table[slot] < 0) {
      table[slot] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(mesh.vertices[i]);
      keys.push_back(key);
    }
    remap[i] = table[slot];
    return remap[i];
  };
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<int, 3> w{map_vertex(t[0]), map_vertex(t[1]), map_vertex(t[2])};
    if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
    out.triangles.push_back(w);
  }
  return out;
}

MeshTopology CheckTopology(const TriMesh& mesh) {
  // Each edge filed under its lower vertex (counting sort, linear): the other vertex and the
  // direction (0: runs lo->hi, 1: hi->lo). Each vertex's few edges are then sorted and counted.
  const size_t nv = mesh.vertices.size();
  std::vector<int> first(nv + 1, 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++first[static_cast<size_t>(std::min(t[k], t[(k + 1) % 3])) + 1];
  }
  for (size_t v = 0; v < nv; ++v) first[v + 1] += first[v];
  std::vector<std::int64_t> edges(static_cast<size_t>(first[nv]));
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      const int lo = std::min(a, b), hi = std::max(a, b);
      edges[static_cast<size_t>(fill[static_cast<size_t>(lo)]++)] =
          2 * static_cast<std::int64_t>(hi) + (a < b ? 0 : 1);
    }
  }
  MeshTopology topo;
  for (size_t v = 0; v < nv; ++v) {
    const auto begin = edges.begin() + first[v], end = edges.begin() + first[v + 1];
    std::sort(begin, end);
    for (auto it = begin; it != end;) {
      const std::int64_t other = *it / 2;
      int n[2] = {0, 0};
      for (; it != end && *it / 2 == other; ++it) ++n[*it % 2];
      const int total = n[0] + n[1];
      if (total == 1) {
        ++topo.open_edges;
      } else if (total > 2) {
        ++topo.non_manifold_edges;
      } else if (n[0] != 1) {
        ++topo.flipped_edges;
      }
    }
  }
  return topo;
}

double SignedVolume(const TriMesh& mesh) {
  if (mesh.vertices.empty()) return 0;
  // About the first vertex: smaller terms, less cancellation far from the origin.
  const Vec3 o = mesh.vertices.front();
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - o, b = mesh.vertices[t[1]] - o,
               c = mesh.vertices[t[2]] - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

void FlipTriangles(TriMesh* mesh) {
  for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
}

Status ConvexHull(const std::vector<Vec3>& points, TriMesh* out) {
  *out = TriMesh{};
  // Distinct points first: qhull needs 4 affinely independent ones (a scan that stops at 4).
  std::vector<PositionKey> distinct;
  for (const Vec3& p : points) {
    if (distinct.size() >= 4) break;
    const PositionKey k = KeyOf(p);
    if (std::find(distinct.begin(), distinct.end(), k) == distinct.end()) distinct.push_back(k);
  }
  if (distinct.size() < 4) {
    return Status::Error("its convex hull is flat (" + std::to_string(distinct.size()) +
                         " distinct vertices; a solid needs at least 4 not in one plane)");
  }
  Vec3 lo = points.front(), hi = points.front();
  for (const Vec3& p : points) {
    if (!p.allFinite())
      return Status::Error("its convex hull cannot be built (a vertex is not finite)");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});

  MemoryStream errors;
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errors.file());
  // Default: merged coplanar facets (C-0), no output. Q5: no check of the outer planes
  // against every point after the build (a third of the time on big meshes; the facets are
  // the same, only qhull's own bound on their distance to the points is not refined).
  // W: a point less than kHullTolerance x the diagonal outside the hull built so far is left
  // out; a finely tessellated curved mesh (a million vertices on a sphere) then gets a hull
  // of the vertices that matter, in a fraction of the time, within that tolerance.
  char command[64];
  std::snprintf(command, sizeof command, "qhull Q5 W%.9g", kHullTolerance * diagonal);
  const int exit_code = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(),
                                     /*ismalloc=*/False, command, nullptr, errors.file());
  std::string error;
  if (exit_code != 0) {
    const std::string text = errors.Text();
    if (exit_code == qh_ERRsingular || text.find("flat") != std::string::npos ||
        text.find("singular") != std::string::npos) {
      error = "its convex hull is flat (all vertices lie in one plane or on one line)";
    } else {
      error = "qhull cannot build its convex hull (" + FirstLine(text) + ")";
    }
  } else {
    // Hull vertices in the order of the input points (deterministic).
    std::vector<int> hull_index(points.size(), -1);  // input point id -> hull vertex
    std::vector<int> ring_ids;                        // every facet's ring, one after another
    std::vector<size_t> ring_start{0};
    std::vector<std::pair<double, int>> around;
    for (facetT* facet = qh->facet_list; facet != nullptr && facet->next != nullptr;
         facet = facet->next) {
      if (facet->upperdelaunay) continue;
      setT* vertices = facet->vertices;
      const int n = qh_setsize(qh, vertices);
      // Sort the facet's vertices counter-clockwise about its outward normal.
      const Vec3 normal(facet->normal[0], facet->normal[1], facet->normal[2]);
      Vec3 centre = Vec3::Zero();
      around.clear();
      for (int i = 0; i < n; ++i) {
        const auto* vertex = static_cast<const vertexT*>(vertices->e[i].p);
        const int id = qh_pointid(qh, vertex->point);
        around.emplace_back(0.0, id);
        centre += points[static_cast<size_t>(id)];
      }
      centre /= static_cast<double>(n);
      const Vec3 u = (points[static_cast<size_t>(around[0].second)] - centre).normalized();
      const Vec3 v = normal.cross(u);
      for (auto& [angle, id] : around) {
        const Vec3 d = points[static_cast<size_t>(id)] - centre;
        angle = std::atan2(d.dot(v), d.dot(u));
      }
      std::sort(around.begin(), around.end());
      for (const auto& [angle, id] : around) {
        ring_ids.push_back(id);
        hull_index[static_cast<size_t>(id)] = 0;
      }
      ring_start.push_back(ring_ids.size());
    }
    int next = 0;
    for (size_t id = 0; id < points.size(); ++id) {
      if (hull_index[id] < 0) continue;
      hull_index[id] = next++;
      out->vertices.push_back(points[id]);
    }
    for (size_t r = 0; r + 1 < ring_start.size(); ++r) {
      const int* ring = ring_ids.data() + ring_start[r];
      const size_t n = ring_start[r + 1] - ring_start[r];
      for (size_t k = 1; k + 1 < n; ++k) {
        out->triangles.push_back({hull_index[static_cast<size_t>(ring[0])],
                                  hull_index[static_cast<size_t>(ring[k])],
                                  hull_index[static_cast<size_t>(ring[k + 1])]});
      }
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int current_long = 0, total_long = 0;
  qh_memfreeshort(qh, &current_long, &total_long);
  if (!error.empty()) return Status::Error(error);

  // A hull thinner than round-off is flat too.
  if (out->triangles.empty() || SignedVolume(*out) <= 1e-12 * diagonal * diagonal * diagonal) {
    *out = TriMesh{};
    return Status::Error("its convex hull is flat (it has no volume)");
  }
  return OkStatus();
}

}  // namespace guidesim
