// Plugin loading through the real dlopen() loader: a built plugin by path and by ID, and every failure mode
// (missing file, not a shared library, a shared library without the entry point, wrong plugin ABI), each a
// UserError naming the path. Uses fresh Registry instances, never the global one.
#include "sph/plugin/PluginApi.hpp"
#include "sph/plugin/PluginLoader.hpp"

#include "../support/UserErrorOf.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

using namespace sph;
namespace fs = std::filesystem;

namespace {

const fs::path kBin = SPH_BINARY_DIR;
const fs::path kPluginDir = kBin / "lib" / "sph" / "plugins";
const fs::path kTestPluginDir = kBin / "test-plugins"; // test-only plugins (tests/CMakeLists.txt)

fs::path freshDir(const std::string& name) {
  fs::path d = kBin / "test-tmp" / "PluginLoaderTest" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using sph::test::userErrorOf;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST(PluginLoader, LoadsShepardByPath) {
  const fs::path so = kPluginDir / "sphplugin_Shepard.so";
  ASSERT_TRUE(fs::exists(so)) << so;
  Registry r;
  PluginLoader loader(r);
  loader.load(so.string());
  ASSERT_TRUE(r.contains("SHEPARD"));
  const auto& e = r.find("SHEPARD", OperatorKind::Interpolation);
  EXPECT_EQ(e.library, fs::weakly_canonical(so).string());
  EXPECT_EQ(r.currentLibrary, "static"); // restored after registration
  ASSERT_EQ(loader.loaded().size(), 1u);
  EXPECT_EQ(loader.loaded()[0], fs::weakly_canonical(so).string());
  EXPECT_NE(r.make<2>("SHEPARD", OperatorKind::Interpolation), nullptr);
  EXPECT_NE(r.make<3>("SHEPARD", OperatorKind::Interpolation), nullptr);
  // Loading the same file again (also via a non-normalised path) is a no-op, not a duplicate-name error.
  EXPECT_NO_THROW(loader.load(so.string()));
  EXPECT_NO_THROW(loader.load((kPluginDir / ".." / "plugins" / "sphplugin_Shepard.so").string()));
  EXPECT_EQ(loader.loaded().size(), 1u);
}

TEST(PluginLoader, LoadsByIdFromSearchPath) {
  // The test executable lives in <build>/bin, so <exe dir>/../lib/sph/plugins is the build's plugin dir.
  const auto path = PluginLoader::searchPath();
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(fs::weakly_canonical(path.back()), fs::weakly_canonical(kPluginDir));
  Registry r;
  PluginLoader loader(r);
  loader.load("Shepard");
  EXPECT_TRUE(r.contains("SHEPARD"));
  const std::string msg = userErrorOf([&] { loader.load("NoSuchPluginId"); });
  EXPECT_TRUE(contains(msg, "plugin 'NoSuchPluginId' not found")) << msg;
  EXPECT_TRUE(contains(msg, "sphplugin_NoSuchPluginId.so")) << msg;
}

TEST(PluginLoader, EnsureModelFindsModelInAnyPlugin) {
  Registry r;
  PluginLoader loader(r);
  loader.ensureModel("UNCORRECTED_GRADIENT"); // file name is the ID, not the model name: falls back to loadAll
  EXPECT_TRUE(r.contains("UNCORRECTED_GRADIENT"));
  EXPECT_TRUE(r.contains("SHEPARD"));
}

TEST(PluginLoader, SearchPathHonoursEnvironment) {
  const char* old = std::getenv("SPH_PLUGIN_PATH");
  const std::string saved = old ? old : "";
  setenv("SPH_PLUGIN_PATH", "/first/dir::/second/dir", 1);
  const auto path = PluginLoader::searchPath();
  if (old) setenv("SPH_PLUGIN_PATH", saved.c_str(), 1);
  else unsetenv("SPH_PLUGIN_PATH");
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path[0], "/first/dir");
  EXPECT_EQ(path[1], "/second/dir");
}

TEST(PluginLoader, NonexistentPathNamesThePath) {
  Registry r;
  PluginLoader loader(r);
  const std::string p = (freshDir("missing") / "sphplugin_Missing.so").string();
  const std::string msg = userErrorOf([&] { loader.load(p); });
  EXPECT_TRUE(contains(msg, p)) << msg;
  EXPECT_TRUE(contains(msg, "not found")) << msg;
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(PluginLoader, NotASharedLibraryNamesThePath) {
  const fs::path p = freshDir("bogus") / "sphplugin_Bogus.so";
  std::ofstream(p) << "this is a text file, not an ELF shared object\n";
  Registry r;
  PluginLoader loader(r);
  const std::string msg = userErrorOf([&] { loader.load(p.string()); });
  EXPECT_TRUE(contains(msg, p.string())) << msg;
  EXPECT_TRUE(contains(msg, "cannot load plugin")) << msg;
  EXPECT_TRUE(loader.loaded().empty());
  EXPECT_TRUE(r.list().empty());
}

TEST(PluginLoader, SharedLibraryWithoutEntryPointNamesThePath) {
  // libsph itself is a perfectly good shared library, but not a plugin.
  const fs::path p = kBin / "lib" / "libsph.so";
  ASSERT_TRUE(fs::exists(p)) << p;
  Registry r;
  PluginLoader loader(r);
  const std::string msg = userErrorOf([&] { loader.load(p.string()); });
  EXPECT_TRUE(contains(msg, p.string())) << msg;
  EXPECT_TRUE(contains(msg, "sph_plugin_descriptor")) << msg;
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(PluginLoader, AbiMismatchIsRefused) {
  const fs::path p = kTestPluginDir / "sphplugin_WrongAbi.so";
  ASSERT_TRUE(fs::exists(p)) << p;
  EXPECT_FALSE(fs::exists(kPluginDir / "sphplugin_WrongAbi.so")); // must never reach the real plugin dir
  Registry r;
  PluginLoader loader(r);
  const std::string msg = userErrorOf([&] { loader.load(p.string()); });
  EXPECT_TRUE(contains(msg, "ABI")) << msg;
  EXPECT_TRUE(contains(msg, "999")) << msg;
  EXPECT_TRUE(contains(msg, std::to_string(kPluginAbiVersion))) << msg;
  EXPECT_TRUE(contains(msg, p.string())) << msg;
  EXPECT_FALSE(r.contains("WRONG_ABI_MODEL")); // its register function was not called
  EXPECT_TRUE(loader.loaded().empty());
}

TEST(PluginLoader, RefusedLibraryOnThePathDoesNotHideTheOthers) {
  // The wrong-ABI test plugin comes first on the path: loadAll still loads every real plugin after it, then
  // reports the refusal once; a second loadAll skips the refused library.
  const char* old = std::getenv("SPH_PLUGIN_PATH");
  const std::string saved = old ? old : "";
  setenv("SPH_PLUGIN_PATH", kTestPluginDir.c_str(), 1);
  Registry r;
  PluginLoader loader(r);
  const std::string msg = userErrorOf([&] { loader.loadAll(); });
  EXPECT_TRUE(contains(msg, "sphplugin_WrongAbi.so' has plugin ABI 999")) << msg;
  EXPECT_TRUE(r.contains("FULL_INVERSE2"));
  EXPECT_FALSE(r.contains("WRONG_ABI_MODEL"));
  ASSERT_EQ(loader.refused().size(), 1u);
  EXPECT_NO_THROW(loader.loadAll());
  EXPECT_NO_THROW(loader.ensureModel("CORRECTED_GRADIENT"));
  if (old) setenv("SPH_PLUGIN_PATH", saved.c_str(), 1);
  else unsetenv("SPH_PLUGIN_PATH");
}
