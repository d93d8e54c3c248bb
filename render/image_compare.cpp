#include "render/image_compare.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace acumen::render {

CompareResult compareImages(const Image& expected, const Image& actual, const CompareOptions& opt) {
  CompareResult r;
  r.sizesMatch = expected.width == actual.width && expected.height == actual.height;
  if (!r.sizesMatch || expected.empty()) return r;
  r.total = static_cast<long>(expected.width) * expected.height;
  r.diff = Image(expected.width, expected.height);
  for (int y = 0; y < expected.height; ++y) {
    for (int x = 0; x < expected.width; ++x) {
      const uint8_t* e = expected.pixel(x, y);
      const uint8_t* a = actual.pixel(x, y);
      int delta = 0;
      for (int c = 0; c < 4; ++c) delta = std::max(delta, std::abs(int(e[c]) - int(a[c])));
      r.maxChannelDelta = std::max(r.maxChannelDelta, delta);
      uint8_t* d = r.diff.pixel(x, y);
      if (delta > opt.channelThreshold) {
        ++r.differing;
        d[0] = 255, d[1] = 0, d[2] = 0;
      } else {  // a faded grey copy of the expected image, so the red marks stand out
        const int grey = (e[0] + e[1] + e[2]) / 3;
        d[0] = d[1] = d[2] = static_cast<uint8_t>(128 + grey / 2);
      }
      d[3] = 255;
    }
  }
  r.match = static_cast<double>(r.differing) <= opt.maxDifferingFraction * r.total;
  return r;
}

bool checkGolden(const Image& actual, const std::string& goldenPath, const std::string& outDir,
                 const std::string& name, std::string* report, const CompareOptions& opt) {
  namespace fs = std::filesystem;
  std::string err;
  const char* regen = std::getenv("ACUMEN_REGEN_GOLDENS");
  if (regen && std::strcmp(regen, "1") == 0) {
    std::error_code ec;
    fs::create_directories(fs::path(goldenPath).parent_path(), ec);
    if (!writePng(actual, goldenPath, &err)) {
      if (report) *report = err;
      return false;
    }
    if (report) *report = "regenerated " + goldenPath;
    return true;
  }
  Image expected;
  bool have = readPng(goldenPath, expected, &err);
  CompareResult r;
  if (have) r = compareImages(expected, actual, opt);
  if (have && r.match) return true;

  std::error_code ec;
  fs::create_directories(outDir, ec);
  const std::string actualPath = outDir + "/" + name + ".actual.png";
  const std::string diffPath = outDir + "/" + name + ".diff.png";
  writePng(actual, actualPath);
  if (!report) return false;
  if (!have) {
    *report = err + " (run with ACUMEN_REGEN_GOLDENS=1 to create it); actual image: " + actualPath;
  } else if (!r.sizesMatch) {
    *report = "size " + std::to_string(actual.width) + "x" + std::to_string(actual.height) +
              " differs from golden " + std::to_string(expected.width) + "x" +
              std::to_string(expected.height) + "; actual image: " + actualPath;
  } else {
    writePng(r.diff, diffPath);
    *report = std::to_string(r.differing) + " of " + std::to_string(r.total) +
              " pixels differ by more than " + std::to_string(opt.channelThreshold) +
              " (max delta " + std::to_string(r.maxChannelDelta) + "); actual: " + actualPath +
              ", diff: " + diffPath;
  }
  return false;
}

}  // namespace acumen::render
