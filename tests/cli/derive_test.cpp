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
  // m*l^2*a'' + m*g*l*sin(a) = 0, solved and simplified (issue 15).
  EXPECT_NE(r.out.find("\na'' = -g*sin(a)/l\n"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("M = "), std::string::npos) << r.out;
}

TEST(CliDerive, DoublePendulumPrintsTheLinearSystem) {
  Result r = run("derive --matrix " + example("lagrange_double_pendulum.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 equations linear in t1'', t2'', M(q) q'' = f(q, q')"), std::string::npos)
      << r.out;
  // The spec's equations (14.3), as a textbook writes them; cos(t1 - t2) occurs twice and
  // is named once.
  EXPECT_NE(r.out.find("cos_t1_t2 = cos(t1 - t2);\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M = [[l1^2*(m1 + m2), l1*l2*m2*cos_t1_t2],\n"
                       "     [l1*l2*m2*cos_t1_t2, l2^2*m2]];\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("f = [-l1*(g*cos(t1)*(m1 + m2) + l2*m2*t2'^2*sin_t1_t2),\n"
                       "     l2*m2*(l1*t1'^2*sin_t1_t2 - g*cos(t2))]\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("// solved"), std::string::npos) << r.out;
}

TEST(CliDerive, RiceWristDynamics) {
  Result r = run("derive " + example("lagrange_ricewrist.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  for (const char* u : {"\nt1'' = ", "\nt2'' = ", "\nt3'' = "}) {
    EXPECT_NE(r.out.find(u), std::string::npos) << u << "\n" << r.out;
  }
  // sin^2 + cos^2 = 1 collapses the inertias; the entries that are identically 0 print as 0
  // (the same mass matrix as SymPy's LagrangesMethod after simplify).
  EXPECT_NE(r.out.find("M = [[I1 + I2 + I3, 0, -I3*sin(t2)],\n"
                       "     [0, I2 + I3, 0],\n"
                       "     [-I3*sin(t2), 0, I3]];\n"),
            std::string::npos)
      << r.out;
  // The middle row is decoupled: solved on its own.
  EXPECT_NE(r.out.find("\nt2'' = -I3*t1'*t3'*cos(t2)/(I2 + I3);\n"), std::string::npos) << r.out;
}

TEST(CliDerive, RodRowsReduceToTheirAccelerations) {
  // Five coordinates, but M is diagonal: each block has one unknown, so the solved form is
  // printed; the rod's x and y rows reduce to x'' = 0.
  Result r = run("derive --solved " + example("lagrange_rod.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\nx'' = 0;\ny'' = 0;\nz'' = -g;\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\na'' = -b'^2*cos(a)*sin(a);\n"), std::string::npos) << r.out;
}

TEST(CliDerive, LatexUsesFracFunctionsAndGreekLetters) {
  fs::create_directories(kTmp);
  fs::path p = kTmp / "greek.acm";
  std::ofstream(p) << "class Main(simulator)\n  private theta := 0.5; theta' := 0; theta'' := 0;"
                      " l := 2; g := 9.81; L := 0 end\n"
                      "  L = 0.5*l^2*theta'^2 + g*l*cos(theta);\n  lagrange L over theta\nend\n";
  Result r = run("derive --latex '" + p.string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\\begin{align*}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("M &= \\begin{pmatrix} l^{2} \\end{pmatrix}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\\ddot{\\theta} &= -\\frac{g \\sin(\\theta)}{l}"), std::string::npos)
      << r.out;
}

TEST(CliDerive, JsonGivesTheMatricesAsStrings) {
  Result r = run("derive --json " + example("lagrange_pendulum.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"M\": [\n        [\n          \"l^2*m\"\n        ]\n      ]"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"f\": [\n        \"-g*l*m*sin(a)\"\n      ]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"solved\": [\n        \"-g*sin(a)/l\"\n      ]"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"kind\": \"lagrange\""), std::string::npos) << r.out;
  EXPECT_EQ(run("derive --json --latex " + example("lagrange_pendulum.acm")).code, 2);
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

// Issue 15 item 4: the constrained system M q'' + J^T lambda = f, J q'' = gamma = -J' q'.
TEST(CliDerive, CartesianPendulumShowsTheConstrainedSystem) {
  Result r = run("derive " + example("lagrange_cartesian_pendulum.acm"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 coordinates and 1 constraint, unknowns x'', z'', lambda1:"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("the engine adds the Baumgarte terms -20 J q' - 100 c"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("M = [[m, 0],\n     [0, m]];\nJ = [[x/l, z/l]];\nf = [0,\n     -g*m];\n"),
            std::string::npos)
      << r.out;
  // x x'' + z z'' = -(x'^2 + z'^2), divided by l; and the tension m (x'^2 + z'^2 - g z)/l on
  // the circle x^2 + z^2 = l^2.
  EXPECT_NE(r.out.find("gamma = [-w1/l];"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("w1 = x'^2 + z'^2;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lambda1 = l*m*(x'^2 - g*z + z'^2)/w2"), std::string::npos) << r.out;

  Result tex = run("derive --latex " + example("lagrange_cartesian_pendulum.acm"));
  EXPECT_EQ(tex.code, 0) << tex.err;
  EXPECT_NE(tex.out.find("J &= \\begin{pmatrix} \\frac{x}{l} & \\frac{z}{l} \\end{pmatrix}"),
            std::string::npos)
      << tex.out;
  EXPECT_NE(tex.out.find("\\gamma &= "), std::string::npos) << tex.out;
  EXPECT_NE(tex.out.find("\\lambda_{1} &= "), std::string::npos) << tex.out;

  Result js = run("derive --json " + example("lagrange_slider_crank.acm"));
  EXPECT_EQ(js.code, 0) << js.err;
  EXPECT_NE(js.out.find("\"constraints\": [\n        \"l1*cos(a) + l2*cos(b) - s\",\n"
                        "        \"l1*sin(a) - l2*sin(b)\"\n      ]"),
            std::string::npos)
      << js.out;
  EXPECT_NE(js.out.find("\"J\": ["), std::string::npos) << js.out;
  EXPECT_NE(js.out.find("\"gamma\": ["), std::string::npos) << js.out;
  EXPECT_NE(js.out.find("\"baumgarteRate\": 10.0"), std::string::npos) << js.out;
}
