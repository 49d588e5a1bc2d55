#pragma once
// Writing OctoMap binary trees (.bt) without OctoMap's debug print: Debian builds liboctomap with
// OCTOMAP_DEBUG on, so OcTree::writeBinary says "Writing N nodes to output stream..." on stderr.
// The file is the one writeBinary makes: maximum-likelihood values, pruned, then the header of
// AbstractOccupancyOcTree::writeBinaryConst and the nodes.
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>

#include "mavex/core/errors.h"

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

}  // namespace mavex::maps
