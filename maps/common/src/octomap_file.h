#pragma once
// OctoMap binary trees (.bt) for the map backends. Writing without OctoMap's debug print: Debian
// builds liboctomap with OCTOMAP_DEBUG on, so OcTree::writeBinary says "Writing N nodes to output
// stream..." on stderr. The file is the one writeBinary makes: maximum-likelihood values, pruned,
// then the header of AbstractOccupancyOcTree::writeBinaryConst and the nodes. Reading only a file
// that mavex::CheckOctomapBinaryFile passes (OctoMap trusts the node stream).
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mavex/core/errors.h"
#include "mavex/core/octomap_format.h"

namespace mavex::maps {

inline void WriteBinaryTree(octomap::OcTree& tree, const std::filesystem::path& file) {
  tree.toMaxLikelihood();
  tree.prune();
  std::ofstream out(file, std::ios::binary);
  out << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres " << tree.getResolution() << "\ndata\n";
  if (tree.getRoot()) tree.writeBinaryNode(out, tree.getRoot());
  if (!out.flush()) throw RuntimeError("cannot write " + file.string());
}

/// Reads `file` into `tree` (cleared first). Throws RuntimeError for a file that is not a whole
/// OcTree, or one of another resolution than `resolution_m`.
inline void ReadBinaryTree(octomap::OcTree& tree, const std::filesystem::path& file, double resolution_m) {
  const OctomapBinaryInfo info = CheckOctomapBinaryFile(file);
  if (std::abs(info.resolution_m - resolution_m) > 1e-9) {
    throw RuntimeError(file.string() + ": resolution " + std::to_string(info.resolution_m) + " m, the map has " +
                       std::to_string(resolution_m) + " m");
  }
  if (!tree.readBinary(file.string())) throw RuntimeError("cannot read the OctoMap file " + file.string());
}

}  // namespace mavex::maps
