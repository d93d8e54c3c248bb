// Icons the platform style has no good picture for, drawn with QPainter at any size, so that
// look-alike actions look different (issue 14: the plot's Reset Zoom and the 3D view's Fit
// both showed the style's folder-like "home" icon).
#pragma once

#include <QIcon>

namespace acumen::ide {

enum class DrawnIcon {
  Home,       // a house: the plot's Reset Zoom (spec 11.8 "home icon")
  FitScene,   // a cube inside four frame corners: the 3D view's Fit (Home key)
  FilmStrip,  // export frames / video
};

QIcon drawnIcon(DrawnIcon which);

}  // namespace acumen::ide
