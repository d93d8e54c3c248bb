// acumen-cli: the headless front end. Each subcommand lives in its own file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <new>
#include <stdexcept>

#include "app/cli/command.h"
#include "core/sim/limits.h"
#include "core/sim/pipeline.h"

namespace acumen::cli {

std::vector<Command>& commands() {
  static std::vector<Command> list;
  return list;
}

int usageError(const std::string& message) {
  std::cerr << "acumen-cli: error: " << message << "\n"
            << "Try 'acumen-cli --help' for more information.\n";
  return 2;
}

bool parseCount(const std::string& s, double max, uint64_t& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (!end || *end != '\0' || !std::isfinite(d) || d < 1 || d > max || d != std::floor(d))
    return false;
  out = static_cast<uint64_t>(d);
  return true;
}

std::string limitMaxText(uint64_t max) {
  int exponent = 0;
  while (max >= 10 && max % 10 == 0) max /= 10, ++exponent;
  return std::to_string(max) + (exponent ? "e" + std::to_string(exponent) : std::string());
}

const sim::LimitInfo* runLimitFlag(const std::string& arg) {
  if (arg.rfind("--", 0) != 0) return nullptr;
  const sim::LimitInfo* l = sim::findLimit(std::string_view(arg).substr(2));
  return l && !l->frontEnd ? l : nullptr;
}

int frontEndLimitOption(const std::vector<std::string>& args, size_t& i, const char* command,
                        FrontEndOptions& options) {
  const std::string& a = args[i];
  const sim::LimitInfo* l =
      a.rfind("--", 0) == 0 ? sim::findLimit(std::string_view(a).substr(2)) : nullptr;
  if (!l || !l->frontEnd) return -1;
  uint64_t n = 0;
  const std::string v = i + 1 < args.size() ? args[++i] : std::string();
  if (!parseCount(v, static_cast<double>(l->max), n))
    return usageError(std::string(command) + ": " + a + " needs a whole number from 1 to " +
                      limitMaxText(l->max) + (v.empty() ? std::string() : ", not " + v));
  sim::RunLimits unused;
  l->set(options, unused, n);
  return 0;
}

int loadModelFile(const std::string& path, SourceFile& out) {
  std::string err;
  SourceFile::Failure why = SourceFile::Failure::None;
  if (SourceFile::load(path, out, &err, SourceFile::kMaxFileBytes, &why)) return 0;
  std::cerr << "acumen-cli: error: " << err << "\n";
  return why == SourceFile::Failure::CannotOpen ? 2 : 1;
}

static void printHelp() {
  auto list = commands();
  std::sort(list.begin(), list.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  std::cout << "Usage: acumen-cli COMMAND [ARGS...]\n\n"
               "Acumen in C++ " ACUMEN_VERSION
               ": check, simulate and render Acumen (2013) models.\n\nCommands:\n";
  for (const auto& c : list)
    if (!c.synopsis.empty()) std::cout << "  " << c.synopsis << "\n";  // empty: internal
  std::cout << "\nOptions:\n  --help     show this help\n  --version  show the version\n"
               "\nExit status: 0 success, 1 error in a model, 2 usage error.\n";
}

}  // namespace acumen::cli

int main(int argc, char** argv) {
  using namespace acumen::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    printHelp();
    return 2;
  }
  const std::string& first = args[0];
  if (first == "--help" || first == "-h" || first == "help") {
    printHelp();
    return 0;
  }
  if (first == "--version") {
    std::cout << "acumen-cli " ACUMEN_VERSION "\n";
    return 0;
  }
  for (const auto& c : commands()) {
    if (c.name != first) continue;
    // Memory exhaustion where no stage reports it itself (a huge model at check) is an
    // error with a message, never an abort.
    try {
      return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
    } catch (const std::bad_alloc&) {
    } catch (const std::length_error&) {
    }
    std::cerr << "acumen-cli: error: out of memory while running '" << first
              << "' (the model is too large for this machine)\n";
    return 1;
  }
  if (!first.empty() && first[0] == '-') return usageError("unknown option '" + first + "'");
  return usageError("unknown command '" + first + "'");
}
