#include "mavex/sim/world_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "mavex/core/errors.h"
#include "mavex/sim/catalog.h"

namespace mavex::sim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "mavex_world_file_test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

const char* const kHeader = "format: mav-worlds/v1\nname: test\n";

TEST(ReadWorldFile, ReadsBoxesPlanesAndPlacements) {
  const fs::path file =
      Write("ok.yaml",
            std::string(kHeader) +
                "description: a room\nelements:\n"
                "  - {id: w, type: box, role: wall, pose: [1, 2, 1.5, 0, 0, 1.5707963267948966], size: [2, 0.2, 3]}\n"
                "  - {id: g, type: plane, role: ground, pose: [0, 0, 0, 0, 0, 0], normal: [0, 0, 1], size: [10, 10]}\n"
                "  - {id: o, type: box, role: floor, optional: true, pose: [0, 0, 3, 0, 0, 0], size: [4, 4, 0.1]}\n");
  const WorldFile world = ReadWorldFile(file);
  EXPECT_EQ(world.name, "test");
  ASSERT_EQ(world.elements.size(), 3u);
  const WorldGeometry geometry = BuildGeometry(world, false);
  EXPECT_EQ(geometry.solid_triangles, 12u);
  EXPECT_EQ(geometry.plane_triangles, 2u);
  // The wall, turned by 90 degrees: 0.2 m along x, 2 m along y.
  EXPECT_TRUE(geometry.bounding_box_W.min_W.isApprox(Eigen::Vector3d(0.9, 1.0, 0.0), 1e-6));
  EXPECT_TRUE(geometry.bounding_box_W.max_W.isApprox(Eigen::Vector3d(1.1, 3.0, 3.0), 1e-6));
  EXPECT_EQ(BuildGeometry(world, true).solid_triangles, 24u);
}

TEST(ReadWorldFile, NamesFileLineAndKeyOfMalformedElements) {
  const fs::path file = Write("bad.yaml", std::string(kHeader) +
                                              "elements:\n"
                                              "  - {id: w, type: cube, pose: [0, 0, 0, 0, 0, 0], size: [1, 1, 1]}\n"
                                              "  - {id: v, type: box, pose: [0, 0, 0], size: [1, 1, 1], colour: red}\n"
                                              "  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: missing.dae}\n");
  try {
    ReadWorldFile(file);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_THAT(text, HasSubstr(file.string() +
                                ":4:19: elements[0].type: expected a string one of: box, plane, mesh, got 'cube'"));
    EXPECT_THAT(text, HasSubstr(":5:30: elements[1].pose: expected a list of numbers with 6 elements"));
    EXPECT_THAT(text, HasSubstr("elements[1].colour: unknown key 'colour'"));
    EXPECT_THAT(text, HasSubstr("elements[2].file: mesh file '" + (file.parent_path() / "missing.dae").string() +
                                "' not found"));
  }
}

TEST(ReadWorldFile, RejectsOtherFormatsAndBrokenYaml) {
  EXPECT_THAT([&] { ReadWorldFile(Write("v2.yaml", "format: mav-worlds/v2\nname: x\nelements: []\n")); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("format: expected a string one of: mav-worlds/v1, got 'mav-worlds/v2'")));
  EXPECT_THAT([&] { ReadWorldFile(Write("syntax.yaml", "format: [\n")); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("YAML syntax error")));
  EXPECT_THAT(
      [&] { ReadWorldFile(Write("dup.yaml", std::string(kHeader) + "name: again\nelements: []\n")); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("dup.yaml:3:1: name: duplicate key 'name' (first at line 2)")));
  EXPECT_THAT([&] { ReadWorldFile("/nonexistent/world.yaml"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("/nonexistent/world.yaml: world file not found")));
}

TEST(BuildGeometry, RejectsAnEmptyWorldAndAnUnreadableMesh) {
  const WorldFile empty = ReadWorldFile(Write("empty.yaml", std::string(kHeader) + "elements: []\n"));
  EXPECT_THAT([&] { BuildGeometry(empty, false); },
              ::testing::ThrowsMessage<RuntimeError>(HasSubstr("the world has no boxes or mesh triangles")));
  Write("garbage.dae", "this is not COLLADA");
  const WorldFile garbage = ReadWorldFile(Write(
      "garbage.yaml",
      std::string(kHeader) + "elements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: garbage.dae}\n"));
  EXPECT_THAT([&] { BuildGeometry(garbage, false); },
              ::testing::ThrowsMessage<RuntimeError>(HasSubstr("garbage.dae: cannot read the mesh")));
}

// They were dropped without a word, and the bounding box printed inf.
TEST(BuildGeometry, RejectsNonFiniteVerticesAndBoxesBeyondAHundredKilometres) {
  Write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n");
  const WorldFile nan = ReadWorldFile(
      Write("nan.yaml",
            std::string(kHeader) + "elements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: nan.obj}\n"));
  EXPECT_THAT([&] { BuildGeometry(nan, false); },
              ::testing::ThrowsMessage<RuntimeError>(HasSubstr("vertices are not finite or lie beyond 1e5 m")));
  EXPECT_THAT(
      [&] {
        ReadWorldFile(Write("huge.yaml",
                            std::string(kHeader) +
                                "elements:\n  - {id: b, type: box, pose: [0, 0, 0, 0, 0, 0], size: [1e308, 1, 1]}\n"));
      },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("elements[0].size: every edge must be at most 1e5 m")));
}

TEST(Catalog, FindsShippedWorldsByName) {
  const std::vector<std::string> names = ShippedWorlds();
  for (const char* name :
       {"apartment", "maze", "powerplant", "office_larics", "nbvp_flat", "forest_tare", "mine_edgar"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  EXPECT_EQ(ShippedWorldFile("maze").filename(), "maze.yaml");
  EXPECT_THAT([] { ShippedWorldFile("apartmnt"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("did you mean 'apartment'?")));
}

}  // namespace
}  // namespace mavex::sim
