// The loader against probe libraries: versions, build ids, missing symbols, failing
// registration and factories, duplicate names, lifetimes, search order.
#include "mavex/core/registry.h"

#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "mavex/core/utility.h"
#include "mavex/core/version.h"
#include "mavex/sim/experiment.h"

namespace mavex {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path Probe(const std::string& name) { return fs::path(MAVEX_PROBE_DIR) / name / ("lib" + name + ".so"); }

std::string LoadError(Registry& registry, const fs::path& file) {
  try {
    registry.LoadLibrary(file);
  } catch (const PluginLoadError& e) {
    return e.what();
  }
  return "";
}

ConfigBlock Block(const std::string& yaml, const std::string& path = "utilities.probe") {
  static ConfigSource source{"probe.yaml", {}};
  return ConfigBlock{YAML::Load(yaml), path, &source, {"type"}};
}

TEST(Registry, LoadsAPluginLibraryAndListsItsPlugins) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  const auto list = registry.List();
  ASSERT_EQ(list.size(), 6u);
  EXPECT_EQ(list[0]->name, "probe/gain");
  EXPECT_EQ(list[0]->role, Role::kUtility);
  EXPECT_EQ(list[0]->library, Probe("probe_good").string());
  ASSERT_EQ(list[0]->parameters.size(), 2u);
  EXPECT_EQ(list[0]->parameters[0].name, "gain");
  EXPECT_EQ(list[0]->parameters[0].default_value, "2.0");
  EXPECT_EQ(list[0]->parameters[0].range, "> 0");
  EXPECT_EQ(registry.Names(Role::kUtility).size(), 6u);
  EXPECT_TRUE(registry.Names(Role::kMap).empty());
}

TEST(Registry, CreatesObjectsThatRunThePluginsCode) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  Context context;
  const Handle<Utility> utility = registry.Create<Utility>("probe/gain", Block("{type: probe/gain, gain: 3}"), context);
  UtilityRequest request;
  request.view_W.position_W.z() = 2.0;
  EXPECT_DOUBLE_EQ(utility->Evaluate(request).value, 6.0);
}

TEST(Registry, RejectsAWrongApiVersionBeforeCallingAnything) {
  Registry registry;
  const std::string error = LoadError(registry, Probe("probe_wrong_api"));
  EXPECT_THAT(error, HasSubstr(Probe("probe_wrong_api").string()));
  EXPECT_THAT(error, HasSubstr("plugin API version 999"));
  EXPECT_THAT(error, HasSubstr("has plugin API version " + std::to_string(MAVEX_PLUGIN_API_VERSION)));
  EXPECT_TRUE(registry.List().empty());
}

TEST(Registry, ReportsAnUndefinedSymbolInTheDynamicLoadersWords) {
  Registry registry;
  const std::string error = LoadError(registry, Probe("probe_undefined_symbol"));
  EXPECT_THAT(error, HasSubstr("undefined symbol: mavex_probe_function_defined_nowhere")) << error;
  EXPECT_THAT(error, ::testing::Not(HasSubstr("Bad file descriptor")));
}

TEST(Registry, RejectsAnotherBuild) {
  Registry registry;
  const std::string error = LoadError(registry, Probe("probe_wrong_build"));
  EXPECT_THAT(error, HasSubstr("built as 'mavex 0.0.1; clang 99; libc++ 1'"));
  EXPECT_THAT(error, HasSubstr(std::string("this mavex is '") + BuildId() + "'"));
}

TEST(Registry, RejectsLibrariesWithoutTheEntryPoints) {
  Registry registry;
  EXPECT_THAT(LoadError(registry, Probe("probe_no_register")), HasSubstr("exports no 'mavex_register_plugins'"));
  EXPECT_THAT(LoadError(registry, Probe("probe_not_plugin")), HasSubstr("not a mavex plugin library"));
  EXPECT_THAT(LoadError(registry, "/nonexistent/libx.so"), HasSubstr("/nonexistent/libx.so: plugin library not found"));
  EXPECT_TRUE(registry.libraries().empty());
}

TEST(Registry, RegistersNothingOfALibraryWhoseRegistrationThrows) {
  Registry registry;
  EXPECT_THAT(LoadError(registry, Probe("probe_register_throws")),
              HasSubstr("registration failed: cannot find my data files"));
  EXPECT_EQ(registry.Find(Role::kUtility, "probe/half"), nullptr);
  EXPECT_TRUE(registry.List().empty());
}

TEST(Registry, RejectsANameRegisteredTwiceNamingBothLibraries) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  const std::string error = LoadError(registry, Probe("probe_duplicate"));
  EXPECT_THAT(error, HasSubstr("plugin 'probe/gain' is registered by both " + Probe("probe_good").string()));
  EXPECT_THAT(error, HasSubstr(Probe("probe_duplicate").string()));
  EXPECT_EQ(registry.List().size(), 6u);
}

// What a plugin throws, from its constructor or from a work call, names the block, the plugin and
// its library, and keeps its mavex type (a ConfigError stays exit code 2).
TEST(Registry, ErrorsOutOfAPluginNameItsBlockPluginAndLibrary) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  Context context;
  const std::string library = Probe("probe_good").string();
  auto origin = [&](const std::string& plugin) { return "utilities.probe (" + plugin + ", " + library + "): "; };
  EXPECT_THAT(
      [&] { registry.Create<Utility>("probe/throws_std", Block("{type: probe/throws_std}"), context); },
      ::testing::ThrowsMessage<RuntimeError>(::testing::StrEq(origin("probe/throws_std") + "failed: factory failed")));
  EXPECT_THAT([&] { registry.Create<Utility>("probe/throws_config", Block("{type: probe/throws_config}"), context); },
              ::testing::ThrowsMessage<ConfigError>(
                  ::testing::StrEq(origin("probe/throws_config") + "probe/throws_config: bad setting")));
  EXPECT_THAT([&] { registry.Create<Utility>("probe/throws_int", Block("{type: probe/throws_int}"), context); },
              ::testing::ThrowsMessage<RuntimeError>(
                  ::testing::StrEq(origin("probe/throws_int") + "threw an exception that is not a std::exception")));
  Handle<Utility> utility =
      registry.Create<Utility>("probe/throws_in_evaluate", Block("{type: probe/throws_in_evaluate}"), context);
  EXPECT_EQ(utility->origin(), "utilities.probe (probe/throws_in_evaluate, " + library + ")");
  UtilityRequest request;
  EXPECT_THAT([&] { utility->Evaluate(request); },
              ::testing::ThrowsMessage<RuntimeError>(
                  ::testing::StrEq(origin("probe/throws_in_evaluate") + "failed: evaluation failed")));
  // The interface's own check of its inputs is the caller's fault: not put on the plugin.
  request.view_W.position_W.x() = std::nan("");
  EXPECT_THAT([&] { utility->Evaluate(request); },
              ::testing::ThrowsMessage<UsageError>(::testing::StartsWith("Utility::Evaluate")));
}

TEST(Registry, PluginDefinedErrorsAreCaughtByTheirMavexBase) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  Context context;
  try {
    registry.Create<Utility>("probe/throws_derived", Block("{type: probe/throws_derived}"), context);
    FAIL() << "expected an exception";
  } catch (const RuntimeError& e) {  // typeinfo of RuntimeError lives in libmavex_core
    EXPECT_THAT(e.what(), ::testing::EndsWith("): probe error from the plugin"));
    EXPECT_THAT(e.origin(), HasSubstr("probe/throws_derived"));
  }
}

// A plugin calling another (a selector its planner): the error names the inner one, once.
TEST(Registry, AnErrorNamesTheInnermostPluginOnce) {
  try {
    try {
      throw std::runtime_error("deep");
    } catch (...) {
      RethrowFrom("path_planner (rrt_star, lib.so)");
    }
  } catch (...) {
    try {
      RethrowFrom("goal_selector (frontier_entropy, lib.so)");
    } catch (const RuntimeError& e) {
      EXPECT_STREQ(e.what(), "path_planner (rrt_star, lib.so): failed: deep");
      EXPECT_EQ(e.origin(), "path_planner (rrt_star, lib.so)");
    }
  }
  EXPECT_THROW(
      {
        try {
          throw UsageError("unnamed");
        } catch (...) {
          RethrowFrom("");  // no origin: unchanged
        }
      },
      UsageError);
}

TEST(Registry, FactoryRejectsABadBlock) {
  Registry registry;
  registry.LoadLibrary(Probe("probe_good"));
  Context context;
  EXPECT_THAT([&] { registry.Create<Utility>("probe/gain", Block("{type: probe/gain, gain: -1, gian: 2}"), context); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("did you mean 'gain'?")));
}

TEST(Registry, AnObjectKeepsItsLibraryLoadedAfterTheRegistryIsGone) {
  Handle<Utility> utility;
  {
    Registry registry;
    registry.LoadLibrary(Probe("probe_good"));
    utility = registry.Create<Utility>("probe/gain", Block("{type: probe/gain, gain: 5}"), Context{});
  }
  void* still_loaded = dlopen(Probe("probe_good").c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(still_loaded, nullptr);
  dlclose(still_loaded);
  UtilityRequest request;
  request.view_W.position_W.z() = 1.0;
  EXPECT_DOUBLE_EQ(utility->Evaluate(request).value, 5.0);  // its code is still there
  utility.reset();  // deletes through the plugin's destructor, then releases the library
}

TEST(Registry, LoadFoldersLetsTheEarlierFolderWinAndReportsEveryFailure) {
  const fs::path a = fs::temp_directory_path() / "mavex_registry_a";
  const fs::path b = fs::temp_directory_path() / "mavex_registry_b";
  fs::remove_all(a);
  fs::remove_all(b);
  fs::create_directories(a);
  fs::create_directories(b);
  fs::copy_file(Probe("probe_good"), a / "libprobe.so");
  fs::copy_file(Probe("probe_duplicate"), b / "libprobe.so");  // same file name: skipped
  fs::copy_file(Probe("probe_wrong_api"), b / "libwrong.so");
  fs::copy_file(Probe("probe_not_plugin"), b / "libzzz.so");
  Registry registry;
  try {
    registry.LoadFolders({a, "/nonexistent", b});
    FAIL() << "expected PluginLoadError";
  } catch (const PluginLoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr((b / "libwrong.so").string() + ": plugin API version 999"));
    EXPECT_THAT(e.what(), HasSubstr((b / "libzzz.so").string() + ": not a mavex plugin library"));
  }
  ASSERT_EQ(registry.libraries().size(), 1u);
  EXPECT_EQ(registry.libraries()[0], a / "libprobe.so");
}

// A truncated copy of a plugin (a copy cut short, a full disk) used to crash every command with
// SIGBUS once dlopen mapped pages past its end; a text file or another machine's library is named.
TEST(Registry, RefusesFilesThatAreNotWholeSharedLibrariesOfThisMachineBeforeLoadingThem) {
  const fs::path dir = fs::temp_directory_path() / "mavex_registry_elf";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(Probe("probe_good"), std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "libcut.so", std::ios::binary) << whole.substr(0, 20000);
  std::ofstream(dir / "libtext.so") << "not a library\n";
  std::string foreign = whole;
  foreign[18] = 40;  // e_machine: ARM
  std::ofstream(dir / "libarm.so", std::ios::binary) << foreign;
  Registry registry;
  EXPECT_THAT(LoadError(registry, dir / "libcut.so"),
              HasSubstr("libcut.so: not a shared library of this machine: truncated: 20000 bytes"));
  EXPECT_THAT(LoadError(registry, dir / "libtext.so"), HasSubstr("libtext.so: not a shared library of this machine: "
                                                                 "not an ELF file"));
  EXPECT_THAT(LoadError(registry, dir / "libarm.so"), HasSubstr("a shared object for another machine (e_machine 40"));
  EXPECT_TRUE(registry.libraries().empty());
}

TEST(Registry, RefusesASystemLibraryFolderAsAPluginFolder) {
  const fs::path dir = fs::temp_directory_path() / "mavex_registry_system";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(Probe("probe_good"), dir / "libprobe.so");
  std::ofstream(dir / "libc.so.6") << "";
  Registry registry;
  try {
    registry.LoadFolders({dir});
    FAIL() << "a system library folder was searched";
  } catch (const PluginLoadError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir.string() + ": a system library folder (it holds libc.so.6)"));
  }
  EXPECT_TRUE(registry.libraries().empty());
}

TEST(Registry, SearchPathOrder) {
  setenv("MAVEX_PLUGIN_PATH", "/env/one::/env/two", 1);
  const std::vector<fs::path> path = Registry::SearchPath({"/config/plugins"});
  unsetenv("MAVEX_PLUGIN_PATH");
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], "/config/plugins");
  EXPECT_EQ(path[1], "/env/one");
  EXPECT_EQ(path[2], "/env/two");
  EXPECT_THAT(path[3].string(), ::testing::EndsWith("lib/mavex/plugins"));  // beside libmavex_core
}

// The whole-config checks that need registered plugins.
class ExperimentWithProbes : public ::testing::Test {
 protected:
  void SetUp() override { registry_.LoadLibrary(Probe("probe_good")); }
  std::string Problems(const std::string& yaml) {
    try {
      CheckExperiment(ConfigDocument::Parse(yaml, "exp.yaml"), registry_, false);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }
  Registry registry_;
};

TEST_F(ExperimentWithProbes, ChecksUtilityBlocksAndReferences) {
  EXPECT_EQ(Problems("utilities:\n  a: {type: probe/gain}\n  b: {type: probe/gain, base: a}\n"), "");
  const std::string text =
      Problems("utilities:\n  a: {type: probe/gain, gain: 0}\n  b: {type: probe/gain, base: aa}\n");
  EXPECT_THAT(text, HasSubstr("exp.yaml:2:31: utilities.a.gain: expected a number > 0, got '0'"));
  EXPECT_THAT(
      text,
      HasSubstr("exp.yaml:3:31: utilities.b.base: no utility 'aa' under utilities:; defined: a, b; did you mean 'a'?"));
  EXPECT_THAT(Problems("utilities:\n  Bad-Name: {type: probe/gain}\n"), HasSubstr("utility names are snake_case"));
}

TEST_F(ExperimentWithProbes, SaysWhenAPluginIsOfAnotherRole) {
  EXPECT_THAT(Problems("map: {type: probe/gain}\n"),
              HasSubstr("map.type: no map plugin 'probe/gain'; registered: (none) ('probe/gain' is a utility plugin)"));
  EXPECT_THAT(Problems("utilities: {u: {type: probe/gian}}\n"), HasSubstr("did you mean 'probe/gain'?"));
}

TEST_F(ExperimentWithProbes, EffectiveConfigFillsPluginDefaults) {
  const Experiment experiment =
      CheckExperiment(ConfigDocument::Parse("utilities: {a: {type: probe/gain}}\n", "exp.yaml"), registry_, false);
  const std::string yaml = experiment.EffectiveYaml(registry_);
  EXPECT_THAT(yaml, HasSubstr("utilities:\n  a:\n    type: probe/gain\n    gain: 2.0  # default\n"));
}

}  // namespace
}  // namespace mavex
