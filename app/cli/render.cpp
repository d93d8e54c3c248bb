// acumen-cli render FILE: simulate a model and draw its `_3D` scene offscreen (spec 10).
//   --at T --out frame.png        the output row nearest T (scene::nearestRow)
//   --frames DIR --fps N          numbered PNGs, frame k showing time t0 + k/N
//   --video out.mp4 --fps N       the same frames piped to ffmpeg
// Every row up to the last one drawn is turned into a frame and validated (10.10): an invalid
// `_3D` stops the run with file:line:col at the `_3D` assignment and the simulated time.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "app/engine_environment.h"
#include "core/scene/frames.h"
#include "core/sim/limits.h"
#include "core/sim/pipeline.h"
#include "core/sim/simulation.h"
#include "core/sim/trace.h"
#include "render/offscreen.h"
#include "render/scene_graph.h"

namespace acumen::cli {
namespace {

constexpr const char* kRenderHelp =
    "Usage: acumen-cli render FILE --at T --out frame.png [OPTIONS]\n"
    "       acumen-cli render FILE --frames DIR --fps N [--from T0] [--to T1] [OPTIONS]\n"
    "       acumen-cli render FILE --video out.mp4 --fps N [--from T0] [--to T1] [OPTIONS]\n"
    "\n"
    "Simulates an Acumen model and renders its _3D scene offscreen (no display needed).\n"
    "A frame at time T shows the output row nearest T (the last of the rows at that time).\n"
    "\n"
    "Options:\n"
    "  --at T              render one frame at simulated time T (with --out)\n"
    "  --out FILE.png      where to write that frame\n"
    "  --frames DIR        write frame_00000.png, frame_00001.png, ... into DIR\n"
    "  --video FILE.mp4    encode the frames with ffmpeg (must be on PATH)\n"
    "  --fps N             frames per simulated second for --frames/--video (default 25)\n"
    "  --from T0           first frame time (default 0)\n"
    "  --to T1             last frame time (default: the end of the run)\n"
    "  --size WxH          image size in pixels (default 640x480)\n"
    "  --semantics ID      the semantics (see 'acumen-cli semantics'); default traditional\n"
    "  --end-time T        override simulator.endTime\n"
    "  --no-axes           hide the axes and the unit cube (the Axis check box, 10.8)\n"
    "  --max-discrete-steps N, --max-objects N, --max-object-depth N,\n"
    "  --max-vector-length N, --max-time-steps N, --max-nesting-depth N,\n"
    "  --max-expansion-nodes N\n"
    "                      the limits of the run, as for 'acumen-cli run' (see its --help)\n"
    "  --help              show this help\n"
    "\n"
    "Exit status: 0 ok, 1 error in the model (syntax, run time or _3D), 2 usage error or a\n"
    "file that cannot be written.\n";

bool parseNumber(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(out);
}

bool parseSize(const std::string& s, int& w, int& h) {
  const size_t x = s.find('x');
  if (x == std::string::npos) return false;
  double a = 0, b = 0;
  if (!parseNumber(s.substr(0, x), a) || !parseNumber(s.substr(x + 1), b)) return false;
  if (a < 1 || b < 1 || a > 8192 || b > 8192 || a != std::floor(a) || b != std::floor(b))
    return false;
  w = static_cast<int>(a), h = static_cast<int>(b);
  return true;
}

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p(path);
  size_t start = 0;
  while (start <= p.size()) {
    size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    std::string dir = p.substr(start, end - start);
    if (dir.empty()) dir = ".";
    if (access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

// "At or before T" with the rounding of row times (0.1 may be 0.09999999999999999).
bool atOrBefore(double rowTime, double t) {
  return rowTime <= t || scene::sameFrameTime(rowTime, t);
}

struct Options {
  std::string file, out, framesDir, video, semanticsId;  // empty: chooseSemantics
  std::optional<double> at, to;
  double from = 0, fps = 25;
  bool fpsGiven = false;
  int width = 640, height = 480;
  bool axes = true;
  sim::SimulationOptions sim;
  FrontEndOptions frontEnd;
};

// Receives the rows and emits each frame once the row nearest its time is known
// (scene::nearestRow's rule, streamed): `a_` is the last row of the previous time, `b_` the
// latest row; a frame between their times is decided when a row of a later time arrives.
class FrameSink : public sim::RowListener {
 public:
  FrameSink(const CompiledModel& m, const Options& o, std::string objDir)
      : builder_(m, std::move(objDir)), opt_(o), renderer_(o.width, o.height) {
    a_.showAxes = b_.showAxes = o.axes;
  }
  bool rendererOk() const { return renderer_.ok(); }
  const std::string& rendererError() const { return renderer_.error(); }

  void onRow(const sim::RowView& row) override {
    if (failed_ || done_) return;
    if (haveB_ && !scene::sameFrameTime(row.time(), tb_)) {
      // The rows at tb_ are complete: the frames up to tb_ can be decided.
      emitUpTo(tb_);
      if (done_ || failed_) return;
      std::swap(a_, b_);
      ta_ = tb_;
      haveA_ = true;
    }
    // Straight into b_: a row at the same time replaces it, and a failed build ends the run
    // (no third scene: at 10^6 shapes each one is 150 MB).
    if (!builder_.build(row, b_, diag_)) {
      failed_ = sceneError_ = true;
      return;
    }
    tb_ = row.time();
    haveB_ = true;
  }

  // The run ended: the remaining frames (up to --to) show the row nearest them.
  void finish(double endTime) {
    if (failed_ || !haveB_) return;
    emitUpTo(opt_.at ? *opt_.at : (opt_.to ? *opt_.to : std::max(endTime, tb_)));
    done_ = true;
  }

  bool done() const { return done_; }
  bool failed() const { return failed_; }
  bool sceneError() const { return sceneError_; }
  const Diagnostic& diagnostic() const { return diag_; }
  const std::string& ioError() const { return ioError_; }
  size_t framesWritten() const { return frames_; }
  const std::vector<std::string>& warnings() const { return graph_.warnings(); }
  void setVideo(std::FILE* pipe) { video_ = pipe; }

 private:
  double nextTime() const { return opt_.at ? *opt_.at : opt_.from + frames_ / opt_.fps; }

  void emitUpTo(double limit) {
    while (!done_ && !failed_ && atOrBefore(nextTime(), limit)) emit();
  }

  // The row nearest the next frame's time, of the two candidates.
  const scene::Scene& pick() const {
    const double t = nextTime();
    if (!haveA_ || atOrBefore(tb_, t) || scene::laterRowIsNearer(ta_, tb_, t)) return b_;
    return a_;
  }

  void emit() {
    const render::Image& img = renderer_.render(graph_, pick());
    if (opt_.at) {
      std::string err;
      if (!render::writePng(img, opt_.out, &err)) fail(err);
      ++frames_;
      done_ = true;
      return;
    }
    if (opt_.to && !atOrBefore(nextTime(), *opt_.to)) {
      done_ = true;
      return;
    }
    if (!opt_.framesDir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "/frame_%05zu.png", frames_);
      std::string err;
      if (!render::writePng(img, opt_.framesDir + name, &err)) return fail(err);
    }
    if (video_ && std::fwrite(img.rgba.data(), 1, img.rgba.size(), video_) != img.rgba.size())
      return fail("ffmpeg stopped reading frames");
    ++frames_;
  }
  void fail(const std::string& e) {
    ioError_ = e;
    failed_ = true;
  }

  scene::FrameBuilder builder_;
  const Options& opt_;
  render::OffscreenRenderer renderer_;
  render::SceneGraph graph_;
  scene::Scene a_, b_;
  double ta_ = 0, tb_ = 0;
  bool haveA_ = false, haveB_ = false, done_ = false, failed_ = false, sceneError_ = false;
  Diagnostic diag_;
  std::string ioError_;
  size_t frames_ = 0;
  std::FILE* video_ = nullptr;
};

int parseArgs(const std::vector<std::string>& args, Options& o, bool& help) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) return false;
      out = args[++i];
      return true;
    };
    auto number = [&](double& d) {
      std::string v;
      return value(v) && parseNumber(v, d);
    };
    double d = 0;
    std::string v;
    if (int rc = frontEndLimitOption(args, i, "render", o.frontEnd); rc >= 0) {
      if (rc) return rc;
    } else if (const sim::LimitInfo* limit = runLimitFlag(a)) {
      // The limits of core/sim/limits.h, as `run` reads them.
      uint64_t n = 0;
      if (!value(v) || !parseCount(v, static_cast<double>(limit->max), n))
        return usageError("render: " + a + " needs a whole number from 1 to " +
                          limitMaxText(limit->max) + (v.empty() ? std::string() : ", not " + v));
      FrontEndOptions unused;
      limit->set(unused, o.sim.limits, n);
    } else if (a == "--help" || a == "-h") {
      help = true;
      return 0;
    } else if (a == "--at") {
      if (!number(d) || d < 0) return usageError("render: --at needs a time >= 0");
      o.at = d;
    } else if (a == "--from") {
      if (!number(d) || d < 0) return usageError("render: --from needs a time >= 0");
      o.from = d;
    } else if (a == "--to") {
      if (!number(d) || d < 0) return usageError("render: --to needs a time >= 0");
      o.to = d;
    } else if (a == "--fps") {
      if (!number(d) || !(d > 0) || d > 10000)
        return usageError("render: --fps needs a positive number");
      o.fps = d;
      o.fpsGiven = true;
    } else if (a == "--end-time") {
      if (!number(d)) return usageError("render: --end-time needs a number");
      o.sim.endTime = d;
    } else if (a == "--size") {
      if (!value(v) || !parseSize(v, o.width, o.height))
        return usageError("render: --size needs WxH, e.g. 640x480 (at most 8192x8192)");
    } else if (a == "--out" || a == "-o") {
      if (!value(o.out)) return usageError("render: --out needs a file name");
    } else if (a == "--frames") {
      if (!value(o.framesDir)) return usageError("render: --frames needs a folder");
    } else if (a == "--video") {
      if (!value(o.video)) return usageError("render: --video needs a file name");
    } else if (a == "--semantics" || a == "-i") {
      if (!value(o.semanticsId)) return usageError("render: --semantics needs an id");
    } else if (a == "--no-axes") {
      o.axes = false;
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("render: unknown option '" + a + "'");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      return usageError("render: more than one model file");
    }
  }
  if (o.file.empty()) return usageError("render: no model file");
  const bool sequence = !o.framesDir.empty() || !o.video.empty();
  if (o.at && sequence) return usageError("render: --at cannot be combined with --frames/--video");
  if (o.at && o.out.empty()) return usageError("render: --at needs --out FILE.png");
  if (!o.at && !o.out.empty()) return usageError("render: --out needs --at T");
  if (!o.at && !sequence) return usageError("render: give --at T --out FILE, --frames or --video");
  if (o.to && *o.to < o.from) return usageError("render: --to is before --from");
  return -1;
}

int runRender(const std::vector<std::string>& args) {
  Options o;
  bool help = false;
  if (int rc = parseArgs(args, o, help); rc >= 0) {
    if (help) std::cout << kRenderHelp;
    return rc;
  }
  const sim::Semantics* semantics =
      o.semanticsId.empty() ? nullptr : sim::registry().find(o.semanticsId);
  if (!o.semanticsId.empty() && !semantics)
    return usageError("render: unknown semantics '" + o.semanticsId +
                      "' (see 'acumen-cli semantics')");
  if (!o.video.empty() && !onPath("ffmpeg")) {
    std::cerr << "acumen-cli: error: --video needs ffmpeg, which is not on PATH (Debian package "
                 "'ffmpeg'); use --frames DIR to get the PNG frames instead\n";
    return 2;
  }
  if (!o.framesDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.framesDir, ec);
    if (!std::filesystem::is_directory(o.framesDir)) {
      std::cerr << "acumen-cli: error: cannot create folder " << o.framesDir << "\n";
      return 2;
    }
  }

  auto loadedSource = std::make_shared<SourceFile>();
  if (int rc = loadModelFile(o.file, *loadedSource)) return rc;
  RunRequest request;
  request.frontEnd = o.frontEnd;
  request.semantics = semantics;
  request.simulation = o.sim;
  request.simulation.engine = app::engineOptionsFromEnvironment();
  LoadedModel loaded = load(loadedSource, request);
  if (!loaded.diags.all().empty()) std::cerr << loaded.rendered();
  if (!loaded) return 1;
  const SourceFile& source = *loaded.file;
  const CompiledModel* model = loaded.model.get();
  sim::Simulation& simulation = *loaded.simulation;

  // OBJ files live in the `_3D` folder beside the model (10.4).
  const std::string objDir =
      (std::filesystem::path(o.file).parent_path() / "_3D").lexically_normal().string();
  FrameSink sink(*model, o, objDir);
  if (!sink.rendererOk()) {
    std::cerr << "acumen-cli: error: offscreen rendering unavailable: " << sink.rendererError()
              << "\n";
    return 2;
  }

  std::FILE* ffmpeg = nullptr;
  if (!o.video.empty()) {
    std::signal(SIGPIPE, SIG_IGN);  // a dying ffmpeg must not kill us; fwrite reports it
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", o.fps);
    auto quote = [](const std::string& s) {
      std::string q = "'";
      for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      return q + "'";
    };
    const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgba -s " +
                            std::to_string(o.width) + "x" + std::to_string(o.height) + " -r " +
                            rate + " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -pix_fmt yuv420p " +
                            quote(o.video);
    ffmpeg = popen(cmd.c_str(), "w");
    if (!ffmpeg) {
      std::cerr << "acumen-cli: error: cannot start ffmpeg\n";
      return 2;
    }
    sink.setVideo(ffmpeg);
  }

  simulation.addListener(&sink);
  sim::RunStatus status = simulation.init();
  while (status == sim::RunStatus::Running && !sink.done() && !sink.failed())
    status = simulation.stepToNextRow();
  if (status == sim::RunStatus::Error) {
    std::cerr << renderDiagnostic(source, *simulation.error());
    if (ffmpeg) pclose(ffmpeg);
    return 1;
  }
  sink.finish(simulation.time());
  for (const std::string& w : sink.warnings()) std::cerr << "acumen-cli: warning: " << w << "\n";
  int rc = 0;
  if (sink.sceneError()) {
    std::cerr << renderDiagnostic(source, sink.diagnostic());
    rc = 1;
  } else if (sink.failed()) {
    std::cerr << "acumen-cli: error: " << sink.ioError() << "\n";
    rc = 2;
  } else if (sink.framesWritten() == 0) {
    std::cerr << "acumen-cli: error: the run produced no output row to draw\n";
    rc = 1;
  }
  if (ffmpeg && pclose(ffmpeg) != 0 && rc == 0) {
    std::cerr << "acumen-cli: error: ffmpeg failed to write " << o.video << "\n";
    rc = 2;
  }
  return rc;
}

RegisterCommand registerRender{{"render", kRenderSynopsis, runRender}};

}  // namespace
}  // namespace acumen::cli
