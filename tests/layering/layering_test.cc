// The layering check itself: it finds each wrong edge of a fixture tree, with file and line,
// and refuses a malformed layers file. The tree's own check is the ctest `layering`.
#include "tests/layering/layering.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace clearrig::layering {
namespace {

const std::filesystem::path kFixture = std::filesystem::path(CLEARRIG_SOURCE_DIR) / "tests/layering/fixture";

TEST(Layering, modules_are_the_folder_under_clearance_or_the_top_folder) {
  EXPECT_EQ(ModuleOf("clearance/poly/zero_exclusion.h"), "poly");
  EXPECT_EQ(ModuleOf("db/queries.cc"), "db");
  EXPECT_EQ(ModuleOf("idl_gen/rig_types.h"), "idl_gen");
  EXPECT_EQ(ModuleOf("zero_exclusion.h"), "");  // beside the including file
  EXPECT_EQ(ModuleOf("clearance/x.h"), "");
}

TEST(Layering, the_fixture_fails_on_exactly_its_wrong_includes) {
  // GIVEN the fixture's layers util < results < runner
  const Layers layers = ParseLayers(kFixture / "layers.txt");
  ASSERT_EQ(layers.layers.size(), 3u);
  EXPECT_EQ(layers.layer_of.at("results"), 1);
  // WHEN its tree is checked
  const auto v = Check(kFixture, {"clearance"}, layers);
  // THEN the upward include, the include of an undeclared module and the undeclared module are
  // reported, sorted by file, and nothing else (downward, own-module and beside-file includes pass)
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].file, "clearance/results/wrong.h");
  EXPECT_EQ(v[0].line, 4);
  EXPECT_EQ(v[0].from, "results");
  EXPECT_EQ(v[0].to, "runner");
  EXPECT_EQ(v[0].Text(),
            "clearance/results/wrong.h:4: results -> runner (#include \"clearance/runner/runner.h\"): 'runner' is not "
            "below 'results' in the layers file");
  EXPECT_EQ(v[1].file, "clearance/rogue/thing.h");
  EXPECT_EQ(v[1].line, 0);
  EXPECT_EQ(v[2].file, "clearance/runner/runner.cc");
  EXPECT_EQ(v[2].line, 4);
  EXPECT_EQ(v[2].to, "web");
}

TEST(Layering, a_malformed_layers_file_is_refused_with_its_line) {
  const std::string path = ::testing::TempDir() + "/layers_dup.txt";
  {
    std::ofstream f(path);
    f << "# comment\nutil results\n\nlti util\n";
  }
  try {
    ParseLayers(path);
    FAIL() << "a module declared twice was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":4: module 'util' declared twice");
  }
  std::remove(path.c_str());
  EXPECT_THROW(ParseLayers(kFixture / "no-such-file.txt"), std::runtime_error);
}

}  // namespace
}  // namespace clearrig::layering
