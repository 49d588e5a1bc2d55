#pragma once
// What is checked of an OctoMap binary tree (.bt) before OctoMap 1.9 reads it. OctoMap's
// readBinary trusts the node stream: it recurses once per "has children" pair with no depth
// limit and reads on past the end of a truncated file, so a few kilobytes of 0xff overflow the
// stack. Map::Load and `mavex report` check the file first.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>

#include "mavex/core/export.h"

namespace mavex {

/// What a well-formed .bt holds: its header, and the node count its stream gives.
struct OctomapBinaryInfo {
  std::string id;             // "OcTree"
  std::uint64_t nodes = 0;    // the header's `size`, equal to the nodes of the stream
  double resolution_m = 0.0;  // the header's `res`
};

/// Reads `in` as OctoMap 1.9's readBinary does (the first line, the header up to `data`, then
/// two bytes per node, depth first) and returns why it is not a whole OcTree (empty when it
/// is): another first line, no `data`, an id other than OcTree, a resolution outside
/// [1e-4, 1e3] m, a node stream deeper than the 16 levels of the tree, cut short, or of another
/// node count than `size`. Fills `info` when given. Leaves `in` anywhere.
MAVEX_API std::string OctomapBinaryProblem(std::istream& in, OctomapBinaryInfo* info = nullptr);

/// The same for a file; throws RuntimeError "FILE: not an OctoMap binary tree (why)".
MAVEX_API OctomapBinaryInfo CheckOctomapBinaryFile(const std::filesystem::path& file);

}  // namespace mavex
