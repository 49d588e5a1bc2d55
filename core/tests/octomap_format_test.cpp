#include "mavex/core/octomap_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

namespace mavex {
namespace {

using ::testing::HasSubstr;

std::string Header(const std::string& size, const std::string& res = "0.1", const std::string& id = "OcTree") {
  return "# Octomap OcTree binary file\n# comment\nid " + id + "\nsize " + size + "\nres " + res + "\ndata\n";
}

// A root with one inner child a level down to the 16th, where it ends in an occupied and a free
// leaf: 16 inner nodes and 2 leaves.
std::string ChainToTheLastLevel(int inner_levels = 16) {
  std::string nodes;
  for (int level = 0; level + 1 < inner_levels; ++level) nodes += std::string("\x03\x00", 2);
  return nodes + std::string("\x06\x00", 2);
}

std::string Problem(const std::string& text, OctomapBinaryInfo* info = nullptr) {
  std::istringstream in(text);
  return OctomapBinaryProblem(in, info);
}

TEST(OctomapBinary, AcceptsAWholeTreeAndReadsItsHeader) {
  OctomapBinaryInfo info;
  EXPECT_EQ(Problem(Header("18") + ChainToTheLastLevel(), &info), "");
  EXPECT_EQ(info.id, "OcTree");
  EXPECT_EQ(info.nodes, 18u);
  EXPECT_DOUBLE_EQ(info.resolution_m, 0.1);
  EXPECT_EQ(Problem(Header("0")), "") << "an empty tree has no node stream";
}

TEST(OctomapBinary, RefusesStreamsOctoMapWouldReadPastTheirEnd) {
  const std::string whole = Header("18") + ChainToTheLastLevel();
  EXPECT_THAT(Problem(whole.substr(0, whole.size() - 1)), HasSubstr("ends early"));
  EXPECT_THAT(Problem(Header("19") + ChainToTheLastLevel()), HasSubstr("size is 19 nodes, the stream holds 18"));
  // 0xff: eight inner children a node, level after level: OctoMap recursed until the stack ran out.
  EXPECT_THAT(Problem(Header("100") + std::string(4096, '\xff')), HasSubstr("last level"));
  EXPECT_THAT(Problem(Header("20") + ChainToTheLastLevel(17)), HasSubstr("last level"));
}

TEST(OctomapBinary, RefusesBadHeaders) {
  const std::string nodes = ChainToTheLastLevel();
  EXPECT_THAT(Problem("# Octomap OcTree file\n" + nodes), HasSubstr("first line"));
  EXPECT_THAT(Problem(Header("18", "0") + nodes), HasSubstr("res 0"));
  EXPECT_THAT(Problem(Header("18", "1e-300") + nodes), HasSubstr("expected [0.0001, 1000] m"));
  EXPECT_THAT(Problem(Header("18", "nan") + nodes), HasSubstr("no 'data'"));
  EXPECT_THAT(Problem(Header("18", "0.1", "ColorOcTree") + nodes), HasSubstr("expected OcTree"));
  EXPECT_THAT(Problem(Header("99999999999") + nodes), HasSubstr("no 'data'"));
  EXPECT_THAT(Problem("# Octomap OcTree binary file\nid OcTree\nsize 18\nres 0.1\n"), HasSubstr("no 'data'"));
}

}  // namespace
}  // namespace mavex
