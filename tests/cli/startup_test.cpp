// acumen-cli start-up (issue 16 item 7): check, run and the other commands must not load the
// render layer (OpenSceneGraph, OSMesa, and LLVM through Mesa); only `acumen-cli render` runs
// the renderer, a separate executable found next to acumen-cli or in libexec/acumen/.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/cli/cli_support.h"

namespace {

namespace fs = std::filesystem;
using cli_test::slurp;
using cli_test::tmpDir;

// The dynamic loader's list of the shared objects a binary loads (what ldd prints).
std::string loadedObjects(const fs::path& exe, const fs::path& dir) {
  const fs::path out = dir / "loaded.txt";
  const std::string cmd =
      "LD_TRACE_LOADED_OBJECTS=1 '" + exe.string() + "' >'" + out.string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return slurp(out);
}

TEST(CliStartup, CheckAndRunLoadNoRenderLayer) {
  const std::string libs = loadedObjects(ACUMEN_CLI, tmpDir("startup"));
  ASSERT_NE(libs.find("libstdc++"), std::string::npos) << libs;  // the listing worked
  EXPECT_EQ(libs.find("libosg"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libOSMesa"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libLLVM"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libGL"), std::string::npos) << libs;
}

TEST(CliStartup, TheRendererLoadsOpenSceneGraphAndOSMesa) {
  if (!ACUMEN_HAS_RENDER)
    GTEST_SKIP() << "built without the render layer (ACUMEN_BUILD_RENDER=OFF: the debug preset)";
  const fs::path helper = fs::path(ACUMEN_CLI).parent_path() / "acumen-cli-render";
  const std::string libs = loadedObjects(helper, tmpDir("startup"));
  EXPECT_NE(libs.find("libosg"), std::string::npos) << libs;
  EXPECT_NE(libs.find("libOSMesa"), std::string::npos) << libs;
}

TEST(CliStartup, RenderWithoutTheRendererIsAClearError) {
  const fs::path dir = tmpDir("startup") / "alone";
  fs::create_directories(dir);
  const fs::path copy = dir / "acumen-cli";
  fs::copy_file(ACUMEN_CLI, copy, fs::copy_options::overwrite_existing);
  const fs::path err = dir / "err.txt";
  const std::string cmd =
      "'" + copy.string() + "' render x.acm --at 0 --out x.png 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string text = slurp(err);
  EXPECT_NE(text.find("acumen-cli: error: render: the renderer acumen-cli-render is not installed"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find((dir / "acumen-cli-render").string()), std::string::npos) << text;
}

}  // namespace
