// Typesetting the LaTeX that core/sym/present.h prints (issue 14 item 6) with QPainter: the
// text is parsed into a small tree of boxes (glyphs, rows, fractions, super/subscripts, roots,
// fences that grow with their content, dot accents, matrices and align* rows), laid out TeX
// fashion around the math axis and painted. Debian has no Qt 6 math typesetting library
// (klatexformula and qwt's MathML engine are Qt 5, and the former runs a TeX installation), and
// the subset present() writes is small, so this is the whole of it.
//
// Grammar of the subset (anything else is shown by name, never an error):
//   seq    := { atom [ '^' arg ] [ '_' arg ] }
//   atom   := '{' seq '}' | '(' seq ')' | \frac arg arg | \sqrt ['[' seq ']'] arg
//           | \left D seq \right D | \dot arg | \ddot arg | \dddot arg
//           | \mathrm{text} | \operatorname{text} | \texttt{text}
//           | \begin{pmatrix} cells \end{pmatrix} | \begin{align*} cells \end{align*}
//           | \greek | \sin ... | \cdot | number | letter | operator
//   cells  := seq { ('&' | '\\') seq }
#pragma once

#include <QColor>
#include <QFont>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <memory>
#include <vector>

class QPainter;

namespace acumen::ide::math {

struct Box;
using BoxPtr = std::unique_ptr<Box>;

struct Box {
  enum class Kind { Glyphs, Space, Row, Frac, Scripts, Sqrt, Fence, Accent, Grid };
  enum class Style { Italic, Upright, Mono };
  enum class Class { Ord, Binary, Relation, Punct };
  Kind kind = Kind::Row;
  // Glyphs: the text drawn; Space: its width in em.
  QString text;
  Style style = Style::Upright;
  Class cls = Class::Ord;
  double em = 0;
  // Row: the items. Frac: numerator, denominator. Scripts: base, superscript, subscript (null
  // when absent). Sqrt: body, index (or null). Fence, Accent: the body. Grid: rows*cols cells.
  std::vector<BoxPtr> kids;
  QChar open, close;  // Fence: '(', ')', '|', '[', ']' or null for none
  int dots = 0;       // Accent
  int rows = 0, cols = 0;
  bool align = false;  // Grid: align* (right, left columns; wide rows) instead of a matrix

  // Layout (Typesetter::layout): size around the baseline, and each child's baseline origin
  // relative to this box's.
  double scale = 1;
  double width = 0, ascent = 0, descent = 0;
  std::vector<QPointF> at;  // per kid
  QRectF rule;              // Frac: the bar; Sqrt: the overline (relative to the origin)
};

// Never fails: unknown commands are shown by name, unbalanced braces are closed at the end.
BoxPtr parseLatex(const QString& latex);

// The drawn pieces, for accessibility and tests: each glyph run with its rectangle, each
// fraction bar, in the coordinates the box was painted at.
struct Placed {
  enum class What { Glyphs, FractionBar, Fence, Root };
  What what;
  QString text;
  QRectF rect;
};

class Typesetter {
 public:
  explicit Typesetter(const QFont& base);
  void layout(Box& box) const { layout(box, 1.0, 0); }
  // `origin` is the left end of the box's baseline.
  void paint(QPainter& p, const Box& box, QPointF origin, const QColor& ink) const;
  void collect(const Box& box, QPointF origin, std::vector<Placed>& out) const;

 private:
  void layout(Box& box, double scale, int fracDepth) const;
  void layoutRow(Box& box, int fracDepth) const;
  void layoutGrid(Box& box, int fracDepth) const;
  QFont font(double scale, Box::Style style) const;
  double em(double scale) const { return m_px * scale; }
  double axis(double scale) const { return m_axis * scale; }

  QFont m_base;
  double m_px = 16;
  double m_axis = 4;
};

// A plain-text reading of the tree (fractions as (a)/(b), scripts as ^ and _), what a screen
// reader is given.
QString describe(const Box& box);

}  // namespace acumen::ide::math
