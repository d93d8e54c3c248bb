// acumen-cli render: one frame, frame sequences, video, and every malformed `_3D` of 10.10
// reported at the `_3D` assignment with the simulated time, never a crash.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string err;
};

const std::string kModels = std::string(ACUMEN_SOURCE_DIR) + "/tests/data/golden/models/";
const std::string kOut = std::string(ACUMEN_BINARY_DIR) + "/render-cli-test-output/";

Result run(const std::string& args, const std::string& env = "") {
  fs::create_directories(kOut);
  // One stderr file per process and call: CTest runs these tests in parallel.
  static int calls = 0;
  const std::string errFile =
      kOut + "stderr_" + std::to_string(getpid()) + "_" + std::to_string(calls++) + ".txt";
  const std::string cmd = env + " " + ACUMEN_CLI + std::string(" render ") + args + " 2>" + errFile;
  Result r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream f(errFile);
  std::stringstream ss;
  ss << f.rdbuf();
  r.err = ss.str();
  fs::remove(errFile);
  return r;
}

bool isPng(const std::string& path, int* w = nullptr, int* h = nullptr) {
  std::ifstream f(path, std::ios::binary);
  unsigned char b[24] = {};
  f.read(reinterpret_cast<char*>(b), 24);
  if (!f || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') return false;
  if (w) *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
  if (h) *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
  return true;
}

TEST(CliRender, OneFrame) {
  const std::string out = kOut + "appear.png";
  fs::remove(out);
  Result r = run(kModels + "appear.acm --at 0.75 --out " + out + " --size 200x150");
  EXPECT_EQ(r.status, 0) << r.err;
  int w = 0, h = 0;
  EXPECT_TRUE(isPng(out, &w, &h));
  EXPECT_EQ(w, 200);
  EXPECT_EQ(h, 150);
}

TEST(CliRender, FrameSequenceSteppedBySimulatedTime) {
  const std::string dir = kOut + "frames";
  fs::remove_all(dir);
  Result r =
      run(kModels + "appear.acm --frames " + dir + " --fps 4 --from 0.25 --to 1.25 --size 80x60");
  EXPECT_EQ(r.status, 0) << r.err;
  // Times 0.25, 0.5, 0.75, 1.0, 1.25: five frames.
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%05d.png", k);
    EXPECT_TRUE(isPng(dir + name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir + "/frame_00005.png"));
}

TEST(CliRender, VideoThroughFfmpeg) {
  const std::string out = kOut + "appear.mp4";
  fs::remove(out);
  Result r = run(kModels + "appear.acm --video " + out + " --fps 10 --size 81x61");
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("ffmpeg"), std::string::npos);
    return;
  }
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_GT(fs::exists(out) ? fs::file_size(out) : 0, 1000u);
}

TEST(CliRender, VideoWithoutFfmpegSaysSo) {
  Result r = run(kModels + "appear.acm --video " + kOut + "x.mp4", "PATH=/nonexistent");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("ffmpeg, which is not on PATH"), std::string::npos) << r.err;
}

TEST(CliRender, UsageErrors) {
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --at 1").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --at x --out a.png").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --at 1 --out a.png --size 0x10").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --frames d --fps 0").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --frames d --from 2 --to 1").status, 2);
  EXPECT_EQ(run(kModels + "appear.acm --at 1 --out a.png --semantics nope").status, 2);
  EXPECT_EQ(run("/nonexistent.acm --at 1 --out a.png").status, 2);
  Result r = run(kModels + "appear.acm --at 1 --out /nonexistent-dir/a.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent-dir/a.png"), std::string::npos) << r.err;
}

// The limits of `run` are options of `render` too (issue 17 item 4): a model whose `_3D`
// holds more values than --max-vector-length can still be drawn by raising it.
TEST(CliRender, TheRunLimitsAreOptions) {
  const std::string out = kOut + "limits.png";
  const std::string args = kModels + "appear.acm --at 0.75 --out " + out + " --size 80x60";
  Result low = run(args + " --max-vector-length 4");
  EXPECT_EQ(low.status, 1);
  EXPECT_NE(low.err.find("limit max-vector-length: --max-vector-length"), std::string::npos)
      << low.err;
  EXPECT_EQ(run(args + " --max-vector-length 1000").status, 0);
  Result nesting = run(args + " --max-nesting-depth 1");
  EXPECT_EQ(nesting.status, 1);
  EXPECT_NE(nesting.err.find("limit max-nesting-depth"), std::string::npos) << nesting.err;
  Result bad = run(args + " --max-objects nan");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("render: --max-objects needs a whole number"), std::string::npos)
      << bad.err;
}

// Each malformed form of 10.10: exit 1, file:line:col of the `_3D` assignment (line 8, column
// 3 in these files), Appendix B's message, the object and the simulated time.
struct Bad {
  const char* file;
  const char* message;
};
class CliRenderErrors : public ::testing::TestWithParam<Bad> {};

TEST_P(CliRenderErrors, DiagnosticAtThe3DAssignment) {
  const Bad& b = GetParam();
  Result r = run(kModels + b.file + " --at 1 --out " + kOut + "bad.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(std::string(b.file) + ":8:3: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("object #0.1 : Thing at time 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("_3D = "), std::string::npos) << r.err;  // the source line is shown
}

INSTANTIATE_TEST_SUITE_P(
    All, CliRenderErrors,
    ::testing::Values(
        Bad{"fail_number.acm", "3 is not a valid `_3D` value"},
        Bad{"fail_string.acm", "\"Sphere\" is not a valid `_3D` value"},
        Bad{"fail_nested.acm", "entries cannot be nested"},
        Bad{"fail_deep.acm", "entries cannot be nested"},
        Bad{"fail_length.acm", "an entry must have 5 or 6 elements"},
        Bad{"fail_kind.acm", "\"Ball\" is not a shape kind"},
        Bad{"fail_kind_int.acm", "3 is not a shape kind"},
        Bad{"fail_sphere_size.acm", "the size of a sphere must be a number"},
        Bad{"fail_cylinder_size.acm", "the size of a cylinder or cone must be two numbers"},
        Bad{"fail_box_size.acm", "the size of a box must be three numbers"},
        Bad{"fail_position.acm", "position, colour and angles must be vectors of three numbers"},
        Bad{"fail_colour.acm", "the colour is 0"},
        Bad{"fail_angles.acm", "the angles are [0, \"a\", 0]"},
        Bad{"fail_nan_position.acm", "the position must be finite, not [NaN"},
        Bad{"fail_inf_position.acm", "the position must be finite, not [0, 0, Infinity]"},
        Bad{"fail_text_bool.acm", "the text must be a string or a number, not true"},
        Bad{"fail_text_object.acm", "the text must be a string or a number, not an object"},
        Bad{"fail_obj_name.acm", "the OBJ file name must be a string"},
        Bad{"fail_obj_missing.acm", "the OBJ file cannot be read"}),
    [](const ::testing::TestParamInfo<Bad>& i) {
      std::string n = i.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(CliRender, ErrorLaterInTheRunNamesItsTime) {
  Result r = run(kModels + "fail_later.acm --at 1 --out " + kOut + "bad.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("an entry must have 5 or 6 elements"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at time 0.5"), std::string::npos) << r.err;
  // Of the two `_3D` assignments, the one in the else branch (line 11) made the bad value.
  EXPECT_NE(r.err.find("fail_later.acm:11:5: error:"), std::string::npos) << r.err;
}

TEST(CliRender, BadViewIsReportedAtItsAssignment) {
  Result r = run(kModels + "fail_view.acm --at 1 --out " + kOut + "bad.png");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(
      r.err.find("fail_view.acm:6:3: error: `_3DView` must be [] or [[px, py, pz], [a, b, c]]"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("object #0 : Main at time 0"), std::string::npos) << r.err;
}

TEST(CliRender, ObjBesideTheModel) {
  const std::string out = kOut + "obj.png";
  Result r = run(kModels + "obj_house.acm --at 0 --out " + out + " --size 120x90");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(isPng(out));
}

}  // namespace
