// acumen-cli subcommands register themselves here; main.cpp dispatches on the first argument.
// Exit codes: 0 ok, 1 model error, 2 usage error.
#pragma once

#include <functional>
#include <string>
#include <vector>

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

// Prints "acumen-cli: error: <message>" and a hint to use --help; returns 2.
int usageError(const std::string& message);

}  // namespace acumen::cli
