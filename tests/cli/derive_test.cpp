// Runs the real acumen-cli binary: `derive` prints the equations of implicit/lagrange (EXT).
#include <gtest/gtest.h>

#include "tests/cli/cli_support.h"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using cli_test::Result;

const fs::path kTmp = cli_test::tmpDir("derive");

Result run(const std::string& args) {
  return cli_test::runCli(kTmp, args);
}

std::string example(const char* name) {
  return "'" + (fs::path(ACUMEN_SOURCE_DIR) / "examples" / name).string() + "'";
}

}  // namespace

TEST(CliDerive, SinglePendulumSolvedForm) {
  Result r = run("derive --solved " + example("lagrange_pendulum.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  // m*l^2*a'' + m*g*l*sin(a) = 0, solved.
  EXPECT_NE(r.out.find("a'' = -(l * (m * g) * sin(a) / (m * (l * l)))"), std::string::npos)
      << r.out;
}

TEST(CliDerive, DoublePendulumPrintsTheLinearSystem) {
  Result r = run("derive --matrix " + example("lagrange_double_pendulum.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("implicit t1'', t2''"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 equations linear in t1'', t2''"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("// solved"), std::string::npos) << r.out;
}

TEST(CliDerive, RiceWristDynamics) {
  Result r = run("derive " + example("lagrange_ricewrist.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* u : {"\nt1'' = ", "\nt2'' = ", "\nt3'' = "}) {
    EXPECT_NE(r.out.find(u), std::string::npos) << u << "\n" << r.out;
  }
}

TEST(CliDerive, ErrorsExitOneWithPosition) {
  fs::create_directories(kTmp);
  fs::path p = kTmp / "nonlinear.acm";
  std::ofstream(p) << "class Main(simulator)\n  private x := 0; x' := 0; x'' := 0 end\n"
                      "  implicit x''\n    x''*x'' = 1\n  end\nend\n";
  Result r = run("derive '" + p.string() + "'");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("nonlinear.acm:4:5: error: equation 1 is not linear in x''"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(run("derive").code, 2);
  EXPECT_EQ(run("derive --bogus x.acm").code, 2);
}
