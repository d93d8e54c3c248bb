// acumen-cli subcommands register themselves here; main.cpp dispatches on the first argument.
// Exit codes: 0 ok, 1 model error, 2 usage error.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/support/source.h"

namespace acumen {
struct FrontEndOptions;
}
namespace acumen::sim {
struct LimitInfo;
}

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

// A count limit: an integer from 1 to `max` (written 1000000 or 1e6); nan, inf, fractions
// and values beyond `max` are refused instead of wrapping around.
bool parseCount(const std::string& s, double max, uint64_t& out);

// "1e6" for 1000000, "4e9" for 4000000000: the largest value of a limit in a usage error.
std::string limitMaxText(uint64_t max);
// The run limit (core/sim/limits.h) that `arg` ("--max-objects") sets, or null; the front
// end's limits are read by frontEndLimitOption.
const sim::LimitInfo* runLimitFlag(const std::string& arg);

// The front end's limits (core/README.md "Limits"), options of check and run. When args[i]
// is --max-nesting-depth or --max-expansion-nodes, reads its value (args[++i]) into
// `options` and returns 0, or prints the usage error and returns 2; returns -1 for any other
// argument.
int frontEndLimitOption(const std::vector<std::string>& args, size_t& i, const char* command,
                        FrontEndOptions& options);
// Their lines of --help (a string literal, for the help texts' concatenations).
#define ACUMEN_CLI_FRONT_END_LIMITS_HELP                                                 \
  "  --max-nesting-depth N  bound on the nesting of the source: parentheses, vectors,\n" \
  "                        calls, statements, operator chains (default 1000)\n"          \
  "  --max-expansion-nodes N  expression nodes the symbolic pass may build per class\n"  \
  "                        (partial, ddt, implicit, lagrange; default 100000)\n"

// Prints "acumen-cli: error: <message>" and a hint to use --help; returns 2.
int usageError(const std::string& message);

// Reads a model file (SourceFile::load). Returns 0, or prints "acumen-cli: error: <reason>"
// and returns the exit status: 2 when the path cannot be opened (no such file, permission
// denied, a directory), 1 when what it names is refused (a device, a FIFO, a file above
// SourceFile::kMaxFileBytes) or cannot be read.
int loadModelFile(const std::string& path, SourceFile& out);

}  // namespace acumen::cli
