#pragma once
// Reading `mav-worlds/v1` world files (configs/worlds/README.md) and assembling their geometry
// into one triangle soup in the world frame.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/types.h"

namespace mavex::sim {

/// One element of a world file: a box, a ground plane or a mesh, with its placement.
struct WorldElement {
  std::string id;
  std::string type;                                   // "box", "plane" or "mesh"
  std::string role;                                   // wall, floor, ground, tree, ... (informative)
  std::vector<double> pose;                           // [x, y, z, roll, pitch, yaw]: R = Rz(yaw) Ry(pitch) Rx(roll)
  std::vector<double> size;                           // box: full edges [x, y, z]; plane: drawn extent [x, y]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // plane normal, in the plane's frame
  std::string file;                                   // mesh file, relative to the world file's folder
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();    // per-axis mesh scale
  std::string submesh;                                // unused by the format so far
  bool optional = false;                              // not part of the original world; off unless asked for

  /// X_W<element>: the rotation and translation of `pose`.
  Eigen::Isometry3d Placement() const;
};

/// A parsed world file.
struct WorldFile {
  std::string name;
  std::filesystem::path file;                // absolute
  std::optional<Aabb> exploration_bounds_W;  // exploration_bounds_m, where the file has one
  std::vector<WorldElement> elements;
};

/// Parses and checks a world file. Throws ConfigError naming file:line:column for malformed
/// YAML, a wrong format tag, unknown keys, bad element fields, and missing mesh files.
WorldFile ReadWorldFile(const std::filesystem::path& file);

/// Triangles in the world frame, metres (float, as the ray caster takes them).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // vertex indices

  std::size_t size() const { return triangles.size(); }
  void Append(const TriangleMesh& other, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& scale);
  Eigen::Vector3f Vertex(std::size_t triangle, int corner) const { return vertices[triangles[triangle][corner]]; }
};

/// The 12 triangles of a box with these full edges, centred on the origin, faces outward.
TriangleMesh BoxMesh(const Eigen::Vector3d& size);

/// A world's geometry, counted as configs/worlds/README.md counts it.
struct WorldGeometry {
  TriangleMesh mesh;                     // everything: solids first, then planes
  std::size_t solid_triangles = 0;       // boxes (12 each) and meshes (lines dropped): the README's count
  std::size_t plane_triangles = 0;       // ground planes, as finite quads of their drawn size
  Aabb bounding_box_W;                   // of the solids (planes left out, as the README's table)
  std::size_t degenerate_triangles = 0;  // zero-area triangles (kept in the count, never hit)
  std::vector<std::string> warnings;
};

/// Assembles the geometry of the non-optional elements (and the optional ones if asked).
/// Meshes are read with Assimp with the settings of configs/worlds/README.md, each file once.
/// Throws RuntimeError for an unreadable mesh and for a world with no solid triangle.
WorldGeometry BuildGeometry(const WorldFile& world, bool include_optional);

/// Reads one mesh file in its own frame (Assimp, README settings). Throws RuntimeError.
TriangleMesh ReadMeshFile(const std::filesystem::path& file);

}  // namespace mavex::sim
