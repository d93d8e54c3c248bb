// Tolerant image comparison for golden-image tests.
#pragma once

#include <string>

#include "render/image.h"

namespace acumen::render {

struct CompareOptions {
  int channelThreshold = 24;            // a pixel differs if any channel differs by more than this
  double maxDifferingFraction = 0.005;  // the images match if at most this fraction differs
};

struct CompareResult {
  bool sizesMatch = false;
  long differing = 0;  // pixels over the threshold
  long total = 0;
  int maxChannelDelta = 0;
  bool match = false;
  Image diff;  // differing pixels red over a faded copy of the expected image
};

CompareResult compareImages(const Image& expected, const Image& actual,
                            const CompareOptions& opt = {});

// Golden test driver. If ACUMEN_REGEN_GOLDENS=1, writes `actual` to `goldenPath` and succeeds.
// Otherwise compares with the golden; on failure writes <outDir>/<name>.actual.png and
// <name>.diff.png and returns false with a message in *report.
bool checkGolden(const Image& actual, const std::string& goldenPath, const std::string& outDir,
                 const std::string& name, std::string* report, const CompareOptions& opt = {});

}  // namespace acumen::render
