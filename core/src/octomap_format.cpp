#include "mavex/core/octomap_format.h"

#include <fstream>

#include "mavex/core/errors.h"

namespace mavex {
namespace {

constexpr char kFirstLine[] = "# Octomap OcTree binary file";
constexpr int kTreeDepth = 16;  // OcTree keys: 16 levels below the root

void SkipLine(std::istream& in) {
  char c = 0;
  do {
    c = static_cast<char>(in.get());
  } while (in.good() && c != '\n');
}

// One node's two bytes and, depth first in child order, its inner children's, as OctoMap reads
// them (OccupancyOcTreeBase::readBinaryNode). Each child has two bits: 10 free leaf, 01 occupied
// leaf, 11 inner node, 00 none.
std::string ReadNode(std::istream& in, int depth, std::uint64_t& nodes) {
  char bytes[2];
  if (!in.read(bytes, 2)) return "the node stream ends early (truncated?)";
  ++nodes;
  for (int half = 0; half < 2; ++half) {
    const auto bits = static_cast<unsigned char>(bytes[half]);
    for (int child = 0; child < 4; ++child) {
      const unsigned pair = (bits >> (2 * child)) & 3u;
      if (pair == 0) continue;
      if (depth + 1 > kTreeDepth) return "a node below the tree's 16 levels";
      if (pair != 3) {
        ++nodes;  // a leaf; an inner node counts itself
        continue;
      }
      if (depth + 1 >= kTreeDepth) return "an inner node at the tree's last level";
      if (std::string problem = ReadNode(in, depth + 1, nodes); !problem.empty()) return problem;
    }
  }
  return "";
}

}  // namespace

std::string OctomapBinaryProblem(std::istream& in, OctomapBinaryInfo* info) {
  std::string line;
  if (!std::getline(in, line) || line.compare(0, sizeof(kFirstLine) - 1, kFirstLine) != 0)
    return std::string("the first line is not '") + kFirstLine + "'";
  // The header as AbstractOcTree::readHeader reads it: whitespace-separated words up to `data`.
  OctomapBinaryInfo header;
  unsigned size = 0;
  bool data = false;
  std::string token;
  while (in.good() && !data) {
    token.clear();
    in >> token;
    if (token == "data") {
      data = true;
      SkipLine(in);
    } else if (token == "id") {
      in >> header.id;
    } else if (token == "res") {
      in >> header.resolution_m;
    } else if (token == "size") {
      in >> size;
    } else {
      SkipLine(in);  // a comment, or a word OctoMap skips with a warning
    }
  }
  if (!data) return "no 'data' line ends the header";
  if (header.id != "OcTree" && header.id != "1") return "id '" + header.id + "', expected OcTree";
  if (!(header.resolution_m >= 1e-4 && header.resolution_m <= 1e3))
    return "res " + std::to_string(header.resolution_m) + " m, expected [0.0001, 1000] m";
  if (size > 0) {
    if (std::string problem = ReadNode(in, 0, header.nodes); !problem.empty()) return problem;
  }
  if (header.nodes != size)
    return "the header's size is " + std::to_string(size) + " nodes, the stream holds " + std::to_string(header.nodes);
  if (info) *info = header;
  return "";
}

OctomapBinaryInfo CheckOctomapBinaryFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RuntimeError(file.string() + ": cannot open the OctoMap file");
  OctomapBinaryInfo info;
  if (const std::string problem = OctomapBinaryProblem(in, &info); !problem.empty())
    throw RuntimeError(file.string() + ": not an OctoMap binary tree (" + problem + ")");
  return info;
}

}  // namespace mavex
