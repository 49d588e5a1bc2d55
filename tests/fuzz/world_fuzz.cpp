// Fuzz target: a mav-worlds/v1 world file, read and assembled into triangles. Mesh elements are
// read (their files must exist) but not assembled: Assimp's readers are not ours to fuzz.
#include <algorithm>

#include "fuzz_target.h"
#include "mavex/sim/world_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = mavex::fuzz::WriteInput(data, size, "world.yaml");
  return mavex::fuzz::ParseExpectingUserErrors([&] {
    mavex::sim::WorldFile world = mavex::sim::ReadWorldFile(file);
    auto& elements = world.elements;
    elements.erase(std::remove_if(elements.begin(), elements.end(), [](const auto& e) { return e.type == "mesh"; }),
                   elements.end());
    (void)mavex::sim::BuildGeometry(world, /*include_optional=*/true);
  });
}
