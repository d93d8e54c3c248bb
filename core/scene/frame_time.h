// Which output row a frame shows: header-only and free of the engine's headers, so Qt code
// can include it anywhere (Qt's `slots` macro clashes with core/eval/store.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace acumen::scene {

// Which output row the frame at simulated time `t` shows (issue 14; CLI `render --at`/`--fps`,
// the IDE's `--at`, seek and frame export all use it). Row times are sums of steps (2 may be
// 1.9999999999999998 or 2.0000000000000004), so "at or before" picked the row one step early.
// The rule: the row whose time is nearest t, hence within half a step of it; a tie goes to the
// later time; of several rows at one time (discrete steps) the last, the settled state. Before
// the first row: row 0; after the last: the last row.
inline bool sameFrameTime(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)});
}
// Between a row at `before` <= t and one at `after` > t: does the later one show t?
inline bool laterRowIsNearer(double before, double after, double t) {
  return after - t <= t - before || sameFrameTime(after, t);
}
// `timeAt(i)` is row i's time, rows in time order; `rows` > 0.
template <class TimeAt>
size_t nearestRow(size_t rows, double t, TimeAt timeAt) {
  // First row after t (not at t within rounding).
  auto after = [&](double x) {
    size_t lo = 0, hi = rows;
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      const double tm = timeAt(mid);
      if (tm <= x || sameFrameTime(tm, x))
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  const size_t first = after(t);
  if (first == 0) return after(timeAt(0)) - 1;  // t before the run: the settled first time
  if (first < rows && laterRowIsNearer(timeAt(first - 1), timeAt(first), t))
    return after(timeAt(first)) - 1;
  return first - 1;
}

}  // namespace acumen::scene
