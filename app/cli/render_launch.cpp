// acumen-cli render: runs the renderer executable acumen-cli-render with the same arguments.
// Only rendering needs OpenSceneGraph and OSMesa (and, through Mesa, LLVM); keeping them out of
// acumen-cli lets check and run start in a few milliseconds. The renderer is looked up next to
// this executable (the build tree) and then at ACUMEN_RENDER_HELPER_REL from it (an install:
// bin/ -> libexec/acumen/). exec keeps the process, so exit status, signals and the standard
// streams are the renderer's own.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "app/cli/command.h"

namespace acumen::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kHelperName = "acumen-cli-render";

std::vector<fs::path> helperCandidates(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = self.parent_path();
  return {dir / name, (dir / ACUMEN_RENDER_HELPER_REL / name).lexically_normal()};
}

int launchRender(const std::vector<std::string>& args) {
  const std::vector<fs::path> candidates = helperCandidates(kHelperName);
  for (const fs::path& helper : candidates) {
    if (access(helper.c_str(), X_OK) != 0) continue;
    std::vector<std::string> owned{helper.string(), "render"};
    owned.insert(owned.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : owned) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    execv(helper.c_str(), argv.data());
    std::cerr << "acumen-cli: error: render: cannot start " << helper.string() << ": "
              << std::strerror(errno) << "\n";
    return 2;
  }
  std::cerr << "acumen-cli: error: render: the renderer " << kHelperName << " is not installed";
  for (size_t i = 0; i < candidates.size(); ++i)
    std::cerr << (i ? " nor at " : " (looked at ") << candidates[i].string();
  std::cerr << (candidates.empty() ? "" : ")") << "\n";
  return 2;
}

const RegisterCommand reg{{"render", kRenderSynopsis, launchRender}};

}  // namespace

std::string findHelper(const std::string& name, std::string* looked) {
  const std::vector<fs::path> candidates = helperCandidates(name);
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (access(candidates[i].c_str(), X_OK) == 0) return candidates[i].string();
    if (looked) *looked += (i ? " and " : "") + candidates[i].string();
  }
  return "";
}
}  // namespace acumen::cli
