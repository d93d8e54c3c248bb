// Runs the real acumen-cli binary for the CLI tests: exit code, stdout and stderr apart.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace cli_test {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

// One folder per test file and process: CTest runs the cases as parallel processes, so a
// shared folder would let one case read another's output.
inline fs::path tmpDir(const std::string& suite) {
  fs::path dir = fs::path(ACUMEN_BINARY_DIR) / ("cli_" + suite + "_tmp") / std::to_string(getpid());
  fs::create_directories(dir);
  return dir;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes `text` to dir/name (the folder made if needed) and returns the path.
inline fs::path writeFile(const fs::path& dir, const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// A path as one shell word (for the command lines runCli builds).
inline std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

inline Result runCli(const fs::path& dir, const std::string& args) {
  fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::string cmd = std::string("'") + ACUMEN_CLI + "' " + args + " >'" + out.string() + "' 2>'" +
                    err.string() + "'";
  int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace cli_test
