// acumen-cli subcommands register themselves here; main.cpp dispatches on the first argument.
// Exit codes: 0 ok, 1 model error, 2 usage error.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/support/source.h"

namespace acumen::cli {

struct Command {
  std::string name;
  std::string synopsis;  // one line for --help, e.g. "check FILE...  check files for errors"
  std::function<int(const std::vector<std::string>& args)> run;  // args after the name
};

std::vector<Command>& commands();

struct RegisterCommand {
  explicit RegisterCommand(Command c) { commands().push_back(std::move(c)); }
};

// `render` runs in its own executable (acumen-cli-render, see CMakeLists.txt); acumen-cli
// registers a launcher under the same name and synopsis (render_launch.cpp).
inline constexpr const char* kRenderSynopsis =
    "render FILE --at T --out F.png | --frames DIR | --video F.mp4  draw the _3D scene";

// A helper executable of acumen-cli (acumen-cli-render, acumen-cli-plot): beside this executable
// (the build tree), then at ACUMEN_RENDER_HELPER_REL from it (an install: libexec/acumen/).
// Empty when neither exists; `looked` lists the places tried.
std::string findHelper(const std::string& name, std::string* looked = nullptr);

// Prints "acumen-cli: error: <message>" and a hint to use --help; returns 2.
int usageError(const std::string& message);

// Reads a model file (SourceFile::load). Returns 0, or prints "acumen-cli: error: <reason>"
// and returns the exit status: 2 when the path cannot be opened (no such file, permission
// denied, a directory), 1 when what it names is refused (a device, a FIFO, a file above
// SourceFile::kMaxFileBytes) or cannot be read.
int loadModelFile(const std::string& path, SourceFile& out);

}  // namespace acumen::cli
