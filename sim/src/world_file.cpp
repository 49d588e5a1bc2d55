#include "mavex/sim/world_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/sim/experiment.h"

namespace mavex::sim {
namespace fs = std::filesystem;

namespace {

constexpr double kMaxExtentM = 1e5;

// The fields of one element, read strictly through the config machinery.
struct ElementConfig {
  WorldElement e;
  template <class V>
  void Visit(V& v) {
    v("id", e.id, "element name").Required();
    v("type", e.type, "element type").Required().OneOf({"box", "plane", "mesh"});
    v("role", e.role, "what the element is (wall, floor, tree, ...)");
    v("pose", e.pose, "[x, y, z, roll, pitch, yaw], m and rad").Required().Size(6);
    v("size", e.size, "box edges [x, y, z] or plane extent [x, y], m").Positive();
    v("normal", e.normal, "plane normal in the plane's frame");
    v("file", e.file, "mesh file, relative to the world file");
    v("scale", e.scale, "per-axis mesh scale").Positive();
    v("submesh", e.submesh, "unused");
    v("optional", e.optional, "not part of the original world");
  }
  void Validate(Rules& rules) const {
    rules.Check(e.type != "box" || e.size.size() == 3, "size", "a box needs size [x, y, z]");
    rules.Check(e.type != "plane" || e.size.size() == 2, "size", "a plane needs size [x, y]");
    rules.Check(e.type != "plane" || e.normal.norm() > 0.0, "normal", "a plane needs a non-zero normal");
    rules.Check(e.type != "mesh" || !e.file.empty(), "file", "a mesh needs a file");
    // A world is at most kMaxExtentM across: 1e308 boxes made the bounding box infinite.
    const auto within = [](const std::vector<double>& values) {
      return std::all_of(values.begin(), values.end(), [](double v) { return std::abs(v) <= kMaxExtentM; });
    };
    rules.Check(within(e.pose), "pose", "every value must lie within +-1e5 (m, rad)");
    rules.Check(within(e.size), "size", "every edge must be at most 1e5 m");
  }
};

struct HeaderConfig {
  std::string format;
  std::string name;
  std::optional<BoundsConfig> exploration_bounds_m;
  template <class V>
  void Visit(V& v) {
    v("format", format, "format tag").Required().OneOf({"mav-worlds/v1"});
    v("name", name, "world name").Required();
    v("exploration_bounds_m", exploration_bounds_m, "volume the planners are limited to");
  }
};

// Descriptive keys of the format that carry no geometry.
const std::vector<std::string> kMetadataKeys{"description",    "sources",    "geometry_taken_from",
                                             "extent_m",       "notes",      "element_counts",
                                             "nominal_size_m", "mesh_files", "elements"};

Eigen::Isometry3d PoseToIsometry(const std::vector<double>& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (pose.size() != 6) return X;
  X.linear() =
      (Eigen::AngleAxisd(pose[5], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pose[4], Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(pose[3], Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose[0], pose[1], pose[2]);
  return X;
}

TriangleMesh UnitBox() {  // [-0.5, 0.5]^3, outward counter-clockwise faces
  TriangleMesh box;
  for (int i = 0; i < 8; ++i)
    box.vertices.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return box;
}

TriangleMesh PlaneQuad(const WorldElement& e) {  // the drawn extent, centred, facing `normal`
  const Eigen::Vector3d n = e.normal.normalized();
  const Eigen::Vector3d t = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = (t - t.dot(n) * n).normalized();
  const Eigen::Vector3d w = n.cross(u);
  const Eigen::Vector3d a = 0.5 * e.size[0] * u, b = 0.5 * e.size[1] * w;
  TriangleMesh quad;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(-a - b), Eigen::Vector3d(a - b), Eigen::Vector3d(a + b), Eigen::Vector3d(-a + b)}) {
    quad.vertices.push_back(p.cast<float>());
  }
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  return quad;
}

}  // namespace

TriangleMesh BoxMesh(const Eigen::Vector3d& size) {
  TriangleMesh box;
  box.Append(UnitBox(), Eigen::Isometry3d::Identity(), size);
  return box;
}

namespace {

bool IsDegenerate(const TriangleMesh& mesh, std::size_t t) {
  const Eigen::Vector3f a = mesh.Vertex(t, 0), b = mesh.Vertex(t, 1), c = mesh.Vertex(t, 2);
  return (b - a).cross(c - a).norm() <= 1e-12f;
}

}  // namespace

Eigen::Isometry3d WorldElement::Placement() const { return PoseToIsometry(pose); }

void TriangleMesh::Append(const TriangleMesh& other, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& scale) {
  const int offset = static_cast<int>(vertices.size());
  for (const Eigen::Vector3f& v : other.vertices) {
    vertices.push_back((X_WO * (scale.cwiseProduct(v.cast<double>()))).cast<float>());
  }
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t.array() + offset);
}

WorldFile ReadWorldFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw ConfigError(path.string() + ": world file not found");
  const fs::path file = fs::absolute(path).lexically_normal();
  // Through ConfigDocument for its syntax errors with positions and its duplicate-key check.
  const ConfigDocument document = ConfigDocument::Load(file);
  const ConfigSource& source = document.source();
  const YAML::Node& root = document.root();
  Diagnostics diagnostics = document.problems();
  const HeaderConfig header = ReadConfig<HeaderConfig>(ConfigBlock{root, "", &source, kMetadataKeys}, diagnostics);

  WorldFile world;
  world.name = header.name;
  world.file = file;
  if (header.exploration_bounds_m)
    world.exploration_bounds_W = Aabb{header.exploration_bounds_m->min, header.exploration_bounds_m->max};
  const YAML::Node elements = Lookup(root, "elements");
  if (!elements.IsDefined() || !elements.IsSequence()) {
    diagnostics.Add(source.Where("elements", elements.IsDefined() ? elements.Mark() : root.Mark()), "elements",
                    "expected a list of elements ({id, type: box|plane|mesh, pose, ...})");
  } else {
    for (std::size_t i = 0; i < elements.size(); ++i) {
      const std::string path_i = "elements[" + std::to_string(i) + "]";
      ElementConfig element = ReadConfig<ElementConfig>(ConfigBlock{elements[i], path_i, &source, {}}, diagnostics);
      if (element.e.type == "mesh" && !element.e.file.empty()) {
        const fs::path mesh = file.parent_path() / element.e.file;
        if (!fs::is_regular_file(mesh, ec)) {
          diagnostics.Add(source.Where(path_i + ".file", Lookup(elements[i], "file").Mark()), path_i + ".file",
                          "mesh file '" + mesh.string() + "' not found");
        }
      }
      world.elements.push_back(std::move(element.e));
    }
  }
  diagnostics.ThrowIfAny();
  return world;
}

TriangleMesh ReadMeshFile(const fs::path& file) {
  Assimp::Importer importer;
  // Gazebo applies <unit> and node transforms but ignores <up_axis> (configs/worlds/README.md).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_LINE | aiPrimitiveType_POINT);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) {
    throw RuntimeError(file.string() + ": cannot read the mesh: " + importer.GetErrorString());
  }
  TriangleMesh mesh;
  std::size_t non_finite = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      mesh.vertices.emplace_back(part->mVertices[v].x, part->mVertices[v].y, part->mVertices[v].z);
      non_finite += !mesh.vertices.back().allFinite() || (mesh.vertices.back().array().abs() > kMaxExtentM).any();
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                  offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (non_finite > 0) {
    throw RuntimeError(file.string() + ": " + std::to_string(non_finite) + " of " +
                       std::to_string(mesh.vertices.size()) +
                       " vertices are not finite or lie beyond 1e5 m; the ground truth and the ray caster would drop "
                       "their triangles without a word");
  }
  return mesh;
}

WorldGeometry BuildGeometry(const WorldFile& world, bool include_optional) {
  WorldGeometry geometry;
  std::map<std::string, TriangleMesh> meshes;  // each file read once
  const TriangleMesh box = UnitBox();
  std::vector<const WorldElement*> planes;
  for (const WorldElement& e : world.elements) {
    if (e.optional && !include_optional) continue;
    if (e.type == "plane") {
      planes.push_back(&e);
    } else if (e.type == "box") {
      geometry.mesh.Append(box, e.Placement(), Eigen::Vector3d(e.size[0], e.size[1], e.size[2]));
    } else {
      auto it = meshes.find(e.file);
      if (it == meshes.end()) it = meshes.emplace(e.file, ReadMeshFile(world.file.parent_path() / e.file)).first;
      if (it->second.triangles.empty()) {
        geometry.warnings.push_back(world.file.string() + ": element '" + e.id + "': mesh '" + e.file +
                                    "' has no triangles");
      }
      geometry.mesh.Append(it->second, e.Placement(), e.scale);
    }
  }
  geometry.solid_triangles = geometry.mesh.size();
  if (geometry.solid_triangles == 0) {
    throw RuntimeError(world.file.string() + ": the world has no boxes or mesh triangles" +
                       (include_optional ? "" : " (its optional elements are off)"));
  }
  Eigen::Vector3f lo = geometry.mesh.vertices[geometry.mesh.triangles[0][0]], hi = lo;
  for (const Eigen::Vector3i& t : geometry.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(geometry.mesh.vertices[t[k]]);
      hi = hi.cwiseMax(geometry.mesh.vertices[t[k]]);
    }
  }
  geometry.bounding_box_W = Aabb{lo.cast<double>(), hi.cast<double>()};
  for (std::size_t t = 0; t < geometry.solid_triangles; ++t)
    geometry.degenerate_triangles += IsDegenerate(geometry.mesh, t);
  if (geometry.degenerate_triangles > 0) {
    geometry.warnings.push_back(
        world.file.string() + ": " + std::to_string(geometry.degenerate_triangles) +
        " zero-area triangles (counted, never hit by rays, no voxel made occupied by them alone)");
  }
  for (const WorldElement* e : planes) geometry.mesh.Append(PlaneQuad(*e), e->Placement(), Eigen::Vector3d::Ones());
  geometry.plane_triangles = geometry.mesh.size() - geometry.solid_triangles;
  return geometry;
}

}  // namespace mavex::sim
