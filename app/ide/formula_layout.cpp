// The parser, the layout (sizes in pixels of the base font, TeX's rules simplified: scripts at
// 70 %, nested fractions at 80 %, everything centred on the math axis) and the painter.
#include "app/ide/formula_layout.h"

#include <QFontMetricsF>
#include <QHash>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace acumen::ide::math {

namespace {

const QHash<QString, QString>& greekLetters() {
  static const QHash<QString, QString> k = {
      {"alpha", "α"},      {"beta", "β"},  {"gamma", "γ"},  {"delta", "δ"},   {"epsilon", "ϵ"},
      {"varepsilon", "ε"}, {"zeta", "ζ"},  {"eta", "η"},    {"theta", "θ"},   {"vartheta", "ϑ"},
      {"iota", "ι"},       {"kappa", "κ"}, {"lambda", "λ"}, {"mu", "μ"},      {"nu", "ν"},
      {"xi", "ξ"},         {"pi", "π"},    {"rho", "ρ"},    {"sigma", "σ"},   {"tau", "τ"},
      {"upsilon", "υ"},    {"phi", "ϕ"},   {"varphi", "φ"}, {"chi", "χ"},     {"psi", "ψ"},
      {"omega", "ω"},      {"Gamma", "Γ"}, {"Delta", "Δ"},  {"Theta", "Θ"},   {"Lambda", "Λ"},
      {"Xi", "Ξ"},         {"Pi", "Π"},    {"Sigma", "Σ"},  {"Upsilon", "Υ"}, {"Phi", "Φ"},
      {"Psi", "Ψ"},        {"Omega", "Ω"}};
  return k;
}

bool isFunctionName(const QString& c) {
  static const QStringList k = {"sin",  "cos",  "tan", "arcsin", "arccos", "arctan", "sinh",
                                "cosh", "tanh", "exp", "ln",     "log",    "max",    "min"};
  return k.contains(c);
}

BoxPtr glyphs(const QString& text, Box::Style style, Box::Class cls = Box::Class::Ord) {
  auto b = std::make_unique<Box>();
  b->kind = Box::Kind::Glyphs;
  b->text = text;
  b->style = style;
  b->cls = cls;
  return b;
}

BoxPtr space(double em) {
  auto b = std::make_unique<Box>();
  b->kind = Box::Kind::Space;
  b->em = em;
  return b;
}

BoxPtr make(Box::Kind kind) {
  auto b = std::make_unique<Box>();
  b->kind = kind;
  return b;
}

// Where a sequence ends.
enum Stop : unsigned {
  kBrace = 1,    // '}'
  kParen = 2,    // ')'
  kRight = 4,    // \right
  kCell = 8,     // '&', '\\', \end
  kBracket = 16  // ']' (the index of \sqrt)
};

class Parser {
 public:
  explicit Parser(const QString& s) : s_(s) {}

  BoxPtr all() {
    BoxPtr row = seq(0);
    while (i_ < s_.size()) {  // stray closers at the top level: skip and go on
      ++i_;
      BoxPtr more = seq(0);
      for (BoxPtr& k : more->kids) row->kids.push_back(std::move(k));
    }
    return row;
  }

 private:
  QChar peek(int k = 0) const { return i_ + k < s_.size() ? s_[i_ + k] : QChar(); }
  bool atEnd() const { return i_ >= s_.size(); }

  void skipBlanks() {
    while (!atEnd()) {
      if (peek().isSpace()) {
        ++i_;
      } else if (peek() == '%') {  // a comment to the end of the line
        while (!atEnd() && peek() != '\n') ++i_;
      } else {
        break;
      }
    }
  }

  // The letters of a command after the backslash (empty for \\, \_, \, ...).
  QString commandAt(int pos) const {
    int j = pos + 1;
    while (j < s_.size() && s_[j].isLetter()) ++j;
    return s_.mid(pos + 1, j - pos - 1);
  }

  bool stopsHere(unsigned stop) const {
    QChar c = peek();
    if (c == '}') return true;  // always ends a sequence; the owner decides what it closes
    if ((stop & kParen) && c == ')') return true;
    if ((stop & kBracket) && c == ']') return true;
    if ((stop & kCell) && c == '&') return true;
    if (c == '\\') {
      if ((stop & kCell) && peek(1) == '\\') return true;
      QString cmd = commandAt(i_);
      if ((stop & kRight) && cmd == "right") return true;
      if ((stop & kCell) && cmd == "end") return true;
      if (cmd == "right" || cmd == "end") return true;  // unmatched: ends every sequence
    }
    return false;
  }

  BoxPtr seq(unsigned stop) {
    BoxPtr row = make(Box::Kind::Row);
    for (;;) {
      skipBlanks();
      if (atEnd() || stopsHere(stop)) break;
      if (peek() == '&' || (peek() == '\\' && peek(1) == '\\')) {  // outside a grid
        i_ += peek() == '&' ? 1 : 2;
        continue;
      }
      BoxPtr a;
      if (peek() == '^' || peek() == '_') {
        a = make(Box::Kind::Row);  // a script with no base
      } else {
        a = atom();
      }
      if (!a) continue;
      row->kids.push_back(scripts(std::move(a)));
    }
    return row;
  }

  BoxPtr scripts(BoxPtr base) {
    BoxPtr sup, sub;
    for (;;) {
      skipBlanks();
      if (peek() == '^' && !sup) {
        ++i_;
        sup = arg();
      } else if (peek() == '_' && !sub) {
        ++i_;
        sub = arg();
      } else {
        break;
      }
    }
    if (!sup && !sub) return base;
    BoxPtr s = make(Box::Kind::Scripts);
    s->kids.push_back(std::move(base));
    s->kids.push_back(std::move(sup));
    s->kids.push_back(std::move(sub));
    return s;
  }

  // A command's argument: a group or one atom.
  BoxPtr arg() {
    skipBlanks();
    if (peek() == '{') return group();
    if (atEnd() || stopsHere(kBrace | kParen | kCell)) return make(Box::Kind::Row);
    BoxPtr a = atom();
    return a ? std::move(a) : make(Box::Kind::Row);
  }

  BoxPtr group() {
    ++i_;  // {
    BoxPtr r = seq(kBrace);
    if (peek() == '}') ++i_;
    return r;
  }

  // The raw text of a {group} (for \mathrm and friends), with \_ unescaped.
  QString rawGroup() {
    skipBlanks();
    if (peek() != '{') return QString();
    int depth = 0;
    QString out;
    for (; !atEnd(); ++i_) {
      QChar c = peek();
      if (c == '{') {
        if (depth++ == 0) continue;
      } else if (c == '}') {
        if (--depth == 0) {
          ++i_;
          break;
        }
      } else if (c == '\\' && !peek(1).isLetter() && !peek(1).isNull()) {
        ++i_;
        c = peek();
      }
      out += c;
    }
    return out;
  }

  QChar delimiter() {
    skipBlanks();
    QChar c = peek();
    if (c.isNull()) return QChar();
    if (c == '\\') {
      QString cmd = commandAt(i_);
      i_ += 1 + static_cast<int>(cmd.size());
      if (cmd.isEmpty()) {  // \| \{ \}
        QChar d = peek();
        ++i_;
        return d == '|' ? QChar(0x2016) : d;
      }
      if (cmd == "lvert" || cmd == "rvert") return '|';
      return QChar();
    }
    ++i_;
    return c == '.' ? QChar() : c;
  }

  BoxPtr fence(QChar open, unsigned stop) {
    BoxPtr f = make(Box::Kind::Fence);
    f->open = open;
    f->kids.push_back(seq(stop));
    return f;
  }

  BoxPtr grid(const QString& env) {
    BoxPtr g = make(Box::Kind::Grid);
    g->align = env.startsWith("align");
    std::vector<std::vector<BoxPtr>> rows(1);
    for (;;) {
      rows.back().push_back(seq(kCell));
      if (atEnd()) break;
      if (peek() == '&') {
        ++i_;
      } else if (peek() == '\\' && peek(1) == '\\') {
        i_ += 2;
        rows.emplace_back();
      } else if (peek() == '\\' && commandAt(i_) == "end") {
        i_ += 4;
        rawGroup();
        break;
      } else {
        ++i_;  // a stray '}' or \right inside a cell
      }
    }
    // A trailing empty row (`a \\ \end`) is no row.
    if (rows.size() > 1 && rows.back().size() == 1 && rows.back()[0]->kids.empty()) rows.pop_back();
    size_t cols = 0;
    for (auto& r : rows) cols = std::max(cols, r.size());
    g->rows = static_cast<int>(rows.size());
    g->cols = static_cast<int>(cols);
    for (auto& r : rows) {
      for (size_t c = 0; c < cols; ++c)
        g->kids.push_back(c < r.size() ? std::move(r[c]) : make(Box::Kind::Row));
    }
    if (env == "pmatrix" || env == "bmatrix" || env == "vmatrix") {
      BoxPtr f = make(Box::Kind::Fence);
      f->open = env == "pmatrix" ? '(' : env == "bmatrix" ? '[' : '|';
      f->close = env == "pmatrix" ? ')' : env == "bmatrix" ? ']' : '|';
      f->kids.push_back(std::move(g));
      return f;
    }
    return g;
  }

  BoxPtr command() {
    QString cmd = commandAt(i_);
    i_ += 1 + static_cast<int>(cmd.size());
    if (cmd.isEmpty()) {  // \_ \, \; \! \{ \} \|
      QChar c = peek();
      ++i_;
      if (c == ',') return space(0.17);
      if (c == ';') return space(0.28);
      if (c == '!') return space(-0.17);
      if (c == ' ') return space(0.33);
      if (c == '|') return glyphs(QString(QChar(0x2016)), Box::Style::Upright);
      return glyphs(QString(c), Box::Style::Upright);
    }
    if (cmd == "frac") {
      BoxPtr f = make(Box::Kind::Frac);
      f->kids.push_back(arg());
      f->kids.push_back(arg());
      return f;
    }
    if (cmd == "sqrt") {
      BoxPtr r = make(Box::Kind::Sqrt);
      BoxPtr index;
      skipBlanks();
      if (peek() == '[') {
        ++i_;
        index = seq(kBracket);
        if (peek() == ']') ++i_;
      }
      r->kids.push_back(arg());
      r->kids.push_back(std::move(index));
      return r;
    }
    if (cmd == "left") {
      QChar open = delimiter();
      BoxPtr f = fence(open, kRight);
      if (peek() == '\\' && commandAt(i_) == "right") {
        i_ += 6;
        f->close = delimiter();
      }
      return f;
    }
    if (cmd == "dot" || cmd == "ddot" || cmd == "dddot") {
      BoxPtr a = make(Box::Kind::Accent);
      a->dots = cmd == "dot" ? 1 : cmd == "ddot" ? 2 : 3;
      a->kids.push_back(arg());
      return a;
    }
    if (cmd == "mathrm" || cmd == "operatorname" || cmd == "text" || cmd == "mathit" ||
        cmd == "texttt") {
      QString t = rawGroup();
      Box::Style st = cmd == "texttt"   ? Box::Style::Mono
                      : cmd == "mathit" ? Box::Style::Italic
                                        : Box::Style::Upright;
      return glyphs(t, st);
    }
    if (cmd == "begin") return grid(rawGroup());
    if (auto it = greekLetters().find(cmd); it != greekLetters().end()) {
      bool upper = cmd[0].isUpper();
      return glyphs(*it, upper ? Box::Style::Upright : Box::Style::Italic);
    }
    if (isFunctionName(cmd)) return glyphs(cmd, Box::Style::Upright);
    if (cmd == "cdot") return glyphs(QStringLiteral("·"), Box::Style::Upright, Box::Class::Binary);
    if (cmd == "times") return glyphs(QStringLiteral("×"), Box::Style::Upright, Box::Class::Binary);
    if (cmd == "pm") return glyphs(QStringLiteral("±"), Box::Style::Upright, Box::Class::Binary);
    if (cmd == "quad") return space(1.0);
    if (cmd == "qquad") return space(2.0);
    return glyphs(cmd, Box::Style::Upright);  // shown by name
  }

  BoxPtr atom() {
    QChar c = peek();
    if (c == '{') return group();
    if (c == '\\') return command();
    if (c == '(') {
      ++i_;
      BoxPtr f = fence('(', kParen);
      if (peek() == ')') {
        ++i_;
        f->close = ')';
      }
      return f;
    }
    if (c.isDigit() || (c == '.' && peek(1).isDigit())) {
      int j = i_;
      while (j < s_.size() && (s_[j].isDigit() || s_[j] == '.')) ++j;
      QString num = s_.mid(i_, j - i_);
      i_ = j;
      return glyphs(num, Box::Style::Upright);
    }
    ++i_;
    if (c.isLetter()) return glyphs(QString(c), Box::Style::Italic);
    if (c == '+') return glyphs(QStringLiteral("+"), Box::Style::Upright, Box::Class::Binary);
    if (c == '-') return glyphs(QString(QChar(0x2212)), Box::Style::Upright, Box::Class::Binary);
    if (c == '=' || c == '<' || c == '>')
      return glyphs(QString(c), Box::Style::Upright, Box::Class::Relation);
    if (c == ',' || c == ';') return glyphs(QString(c), Box::Style::Upright, Box::Class::Punct);
    if (c == '}' || c == ')' || c == ']') return nullptr;  // unbalanced: dropped
    if (c == '~') return space(0.33);
    return glyphs(QString(c), Box::Style::Upright);
  }

  const QString& s_;
  int i_ = 0;
};

constexpr double kScriptScale = 0.7;
constexpr double kMinScale = 0.5;

}  // namespace

BoxPtr parseLatex(const QString& latex) {
  return Parser(latex).all();
}

Typesetter::Typesetter(const QFont& base) : m_base(base) {
  QFontMetricsF fm(base);
  m_px = base.pixelSize() > 0 ? base.pixelSize() : fm.height() / 1.2;
  m_axis = fm.xHeight() * 0.5;
}

QFont Typesetter::font(double scale, Box::Style style) const {
  QFont f = m_base;
  f.setPixelSize(std::max(6, static_cast<int>(std::lround(m_px * scale))));
  f.setItalic(style == Box::Style::Italic);
  if (style == Box::Style::Mono) {
    f.setFamilies({QStringLiteral("DejaVu Sans Mono"), QStringLiteral("monospace")});
    f.setStyleHint(QFont::Monospace);
  }
  return f;
}

void Typesetter::layout(Box& b, double scale, int fracDepth) const {
  b.scale = scale;
  b.at.assign(b.kids.size(), QPointF());
  const double e = em(scale), ax = axis(scale);
  switch (b.kind) {
    case Box::Kind::Glyphs: {
      QFontMetricsF fm(font(scale, b.style));
      b.width = fm.horizontalAdvance(b.text);
      QRectF ink = fm.tightBoundingRect(b.text);
      b.ascent = std::max(fm.xHeight(), -ink.top());
      b.descent = std::max(0.0, ink.bottom());
      if (b.style == Box::Style::Italic) b.width += 0.06 * e;  // italic correction
      break;
    }
    case Box::Kind::Space:
      b.width = b.em * e;
      b.ascent = b.descent = 0;
      break;
    case Box::Kind::Row:
      layoutRow(b, fracDepth);
      break;
    case Box::Kind::Frac: {
      double s = fracDepth == 0 ? scale : std::max(kMinScale, scale * 0.8);
      Box& num = *b.kids[0];
      Box& den = *b.kids[1];
      layout(num, s, fracDepth + 1);
      layout(den, s, fracDepth + 1);
      double t = std::max(1.0, 0.055 * e), gap = 0.16 * e, pad = 0.12 * e;
      b.width = std::max(num.width, den.width) + 2 * pad;
      b.at[0] = QPointF((b.width - num.width) / 2, -(ax + t / 2 + gap + num.descent));
      b.at[1] = QPointF((b.width - den.width) / 2, -(ax - t / 2 - gap - den.ascent));
      b.rule = QRectF(0.5 * pad, -ax - t / 2, b.width - pad, t);
      b.ascent = ax + t / 2 + gap + num.descent + num.ascent;
      b.descent = -(ax - t / 2 - gap - den.ascent) + den.descent;
      break;
    }
    case Box::Kind::Scripts: {
      Box& base = *b.kids[0];
      layout(base, scale, fracDepth);
      double s = std::max(kMinScale, scale * kScriptScale), w = 0;
      b.ascent = base.ascent;
      b.descent = base.descent;
      double x = base.width + 0.04 * e;
      if (Box* sup = b.kids[1].get()) {
        layout(*sup, s, fracDepth);
        double shift = std::max(0.42 * e, base.ascent - 0.3 * e);
        b.at[1] = QPointF(x, -shift);
        b.ascent = std::max(b.ascent, shift + sup->ascent);
        w = std::max(w, sup->width);
      }
      if (Box* sub = b.kids[2].get()) {
        layout(*sub, s, fracDepth);
        double shift = std::max(0.22 * e, base.descent + 0.06 * e);
        if (b.kids[1]) shift = std::max(shift, 0.3 * e);
        // An accent's dots stay clear of the subscript; an italic base tucks it in a little.
        b.at[2] = QPointF(
            x - (base.kind == Box::Kind::Glyphs && base.style == Box::Style::Italic ? 0.06 * e : 0),
            shift);
        b.descent = std::max(b.descent, shift + sub->descent);
        w = std::max(w, sub->width);
      }
      b.width = x + w + 0.04 * e;
      break;
    }
    case Box::Kind::Sqrt: {
      Box& body = *b.kids[0];
      layout(body, scale, fracDepth);
      double t = std::max(1.0, 0.055 * e), gap = 0.12 * e, sign = 0.62 * e, x = 0;
      if (Box* index = b.kids[1].get()) {
        layout(*index, std::max(kMinScale, scale * 0.55), fracDepth);
        x = std::max(0.0, index->width - 0.3 * sign);
      }
      b.ascent = std::max(body.ascent, 0.7 * e) + gap + t;
      b.descent = body.descent + 0.08 * e;
      b.at[0] = QPointF(x + sign + 0.05 * e, 0);
      b.rule = QRectF(x, -b.ascent, sign + body.width + 0.1 * e, t);  // sign box + overline
      b.width = x + sign + body.width + 0.15 * e;
      if (Box* index = b.kids[1].get())
        b.at[1] = QPointF(0, -(b.ascent - b.descent) * 0.35 - index->descent);
      break;
    }
    case Box::Kind::Fence: {
      Box& body = *b.kids[0];
      layout(body, scale, fracDepth);
      // Symmetric about the axis and a little taller than the body.
      double half = std::max({body.ascent - ax, body.descent + ax, 0.5 * e}) + 0.1 * e;
      double side = 0.34 * e * std::min(1.6, std::max(1.0, half / (0.6 * e)));
      double left = b.open.isNull() ? 0 : side, right = b.close.isNull() ? 0 : side;
      b.at[0] = QPointF(left, 0);
      b.width = left + body.width + right;
      b.ascent = ax + half;
      b.descent = half - ax;
      b.rule = QRectF(0, -b.ascent, side, 2 * half);  // one delimiter's box at the left
      break;
    }
    case Box::Kind::Accent: {
      Box& body = *b.kids[0];
      layout(body, scale, fracDepth);
      b.width = body.width;
      b.ascent = std::max(body.ascent, 0.7 * e) + 0.22 * e;
      b.descent = body.descent;
      break;
    }
    case Box::Kind::Grid:
      layoutGrid(b, fracDepth);
      break;
  }
}

void Typesetter::layoutRow(Box& b, int fracDepth) const {
  const double e = em(b.scale);
  double x = 0;
  b.ascent = 0.7 * e;  // an empty row still has a height
  b.descent = 0;
  const Box* prev = nullptr;
  bool prevUnary = false;
  const bool small = b.scale < 0.95;  // scripts and nested fractions: tighter
  const double med = small ? 0.1 : 0.22, thick = small ? 0.12 : 0.28;
  for (size_t k = 0; k < b.kids.size(); ++k) {
    Box& kid = *b.kids[k];
    layout(kid, b.scale, fracDepth);
    // Spacing by class, as TeX: binary operators get medium space unless they are unary
    // (first, or after another operator), relations thick space, punctuation space after.
    Box::Class c = kid.kind == Box::Kind::Glyphs ? kid.cls : Box::Class::Ord;
    Box::Class pc = prev && prev->kind == Box::Kind::Glyphs ? prev->cls : Box::Class::Ord;
    bool unary = c == Box::Class::Binary && (!prev || pc != Box::Class::Ord);
    // A relation is spaced on both sides, also at the start of an align* column (`&=`).
    double before = c == Box::Class::Relation ? thick : 0;
    if (prev) {
      if (c == Box::Class::Binary && !unary) before += med;
      if (pc == Box::Class::Binary && !prevUnary) before += med;
      if (pc == Box::Class::Relation) before += thick;
      if (pc == Box::Class::Punct) before += 0.17;
      // Juxtaposed factors (`g l m`): a hair of space, which TeX's math fonts build in.
      if (c == Box::Class::Ord && pc == Box::Class::Ord && prev->kind != Box::Kind::Space &&
          kid.kind != Box::Kind::Space)
        before += 0.07;
    }
    prevUnary = unary;
    x += before * e;
    b.at[k] = QPointF(x, 0);
    x += kid.width;
    b.ascent = std::max(b.ascent, kid.ascent);
    b.descent = std::max(b.descent, kid.descent);
    prev = &kid;
  }
  b.width = x;
}

void Typesetter::layoutGrid(Box& b, int fracDepth) const {
  const double e = em(b.scale);
  const int R = b.rows, C = b.cols;
  std::vector<double> colW(static_cast<size_t>(C), 0), rowA(static_cast<size_t>(R), 0),
      rowD(static_cast<size_t>(R), 0);
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) {
      Box& cell = *b.kids[static_cast<size_t>(r * C + c)];
      layout(cell, b.scale, fracDepth);
      colW[static_cast<size_t>(c)] = std::max(colW[static_cast<size_t>(c)], cell.width);
      rowA[static_cast<size_t>(r)] = std::max(rowA[static_cast<size_t>(r)], cell.ascent);
      rowD[static_cast<size_t>(r)] = std::max(rowD[static_cast<size_t>(r)], cell.descent);
    }
  }
  double colGap = b.align ? 0 : 0.9 * e, rowGap = b.align ? 0.75 * e : 0.35 * e;
  double total = 0;
  for (int r = 0; r < R; ++r)
    total += rowA[static_cast<size_t>(r)] + rowD[static_cast<size_t>(r)] + (r ? rowGap : 0);
  // A matrix is centred on the axis; align* hangs from its first row's baseline.
  double top = b.align ? -(R ? rowA[0] : 0) : -(axis(b.scale) + total / 2);
  double y = top;
  for (int r = 0; r < R; ++r) {
    y += (r ? rowGap : 0) + rowA[static_cast<size_t>(r)];
    double x = b.align ? 0 : 0.1 * e;
    for (int c = 0; c < C; ++c) {
      size_t k = static_cast<size_t>(r * C + c);
      double w = colW[static_cast<size_t>(c)], cw = b.kids[k]->width;
      double dx = b.align ? (c % 2 == 0 ? w - cw : 0) : (w - cw) / 2;
      b.at[k] = QPointF(x + dx, y);
      x += w + (c + 1 < C ? colGap : 0);
    }
    y += rowD[static_cast<size_t>(r)];
  }
  double w = 0;
  for (double cw : colW) w += cw;
  b.width = w + (C > 1 ? colGap * (C - 1) : 0) + (b.align ? 0 : 0.2 * e);
  b.ascent = -top;
  b.descent = y;
}

namespace {

void drawDelimiter(QPainter& p, QChar d, const QRectF& box, double stroke, bool left) {
  if (d.isNull()) return;
  QPainterPath path;
  double x0 = box.left(), x1 = box.right(), top = box.top(), bot = box.bottom();
  double mid = (top + bot) / 2;
  if (d == '(' || d == ')') {
    bool open = d == '(';
    double outer = open ? x1 - 0.18 * box.width() : x0 + 0.18 * box.width();
    double inner = open ? x0 + 0.22 * box.width() : x1 - 0.22 * box.width();
    path.moveTo(outer, top);
    path.quadTo(inner, mid, outer, bot);
  } else if (d == '[' || d == ']') {
    bool open = d == '[';
    double a = open ? x1 - 0.25 * box.width() : x0 + 0.25 * box.width();
    double b = open ? x0 + 0.3 * box.width() : x1 - 0.3 * box.width();
    path.moveTo(a, top);
    path.lineTo(b, top);
    path.lineTo(b, bot);
    path.lineTo(a, bot);
  } else if (d == '|' || d == QChar(0x2016)) {
    double x = (x0 + x1) / 2;
    path.moveTo(x, top);
    path.lineTo(x, bot);
    if (d == QChar(0x2016)) {
      path.moveTo(x + 2 * stroke, top);
      path.lineTo(x + 2 * stroke, bot);
    }
  } else {
    p.drawText(box, Qt::AlignCenter, QString(d));
    return;
  }
  Q_UNUSED(left);
  p.strokePath(path, QPen(p.pen().color(), stroke, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
}

}  // namespace

void Typesetter::paint(QPainter& p, const Box& b, QPointF o, const QColor& ink) const {
  const double e = em(b.scale);
  p.setPen(ink);
  switch (b.kind) {
    case Box::Kind::Glyphs:
      p.setFont(font(b.scale, b.style));
      p.drawText(o, b.text);
      return;
    case Box::Kind::Space:
      return;
    case Box::Kind::Frac:
      p.fillRect(b.rule.translated(o), ink);
      break;
    case Box::Kind::Sqrt: {
      QRectF r = b.rule.translated(o);
      double t = r.height(), sign = 0.62 * e;
      double x = r.left(), bottom = o.y() + b.descent - 0.04 * e;
      QPainterPath path;
      path.moveTo(x + 0.05 * sign, o.y() - axis(b.scale) * 0.9);
      path.lineTo(x + 0.22 * sign, o.y() - axis(b.scale) * 1.25);
      path.lineTo(x + 0.5 * sign, bottom);
      path.lineTo(x + sign, r.top() + t / 2);
      path.lineTo(r.right(), r.top() + t / 2);
      p.strokePath(path, QPen(ink, t, Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
      break;
    }
    case Box::Kind::Fence: {
      double stroke = std::max(1.2, 0.07 * e);
      QRectF left = b.rule.translated(o);
      QRectF right(o.x() + b.width - left.width(), left.top(), left.width(), left.height());
      drawDelimiter(p, b.open, left, stroke, true);
      drawDelimiter(p, b.close, right, stroke, false);
      break;
    }
    case Box::Kind::Accent: {
      const Box& body = *b.kids[0];
      double r = std::max(1.0, 0.055 * e), gap = 0.2 * e;
      double cx = o.x() + body.width / 2 + 0.06 * e, y = o.y() - b.ascent + 0.1 * e;
      p.setRenderHint(QPainter::Antialiasing, true);
      for (int k = 0; k < b.dots; ++k) {
        double x = cx + (k - (b.dots - 1) / 2.0) * gap;
        p.setBrush(ink);
        p.setPen(Qt::NoPen);
        p.drawEllipse(QPointF(x, y), r, r);
      }
      p.setPen(ink);
      p.setBrush(Qt::NoBrush);
      break;
    }
    default:
      break;
  }
  for (size_t k = 0; k < b.kids.size(); ++k)
    if (b.kids[k]) paint(p, *b.kids[k], o + b.at[k], ink);
}

void Typesetter::collect(const Box& b, QPointF o, std::vector<Placed>& out) const {
  switch (b.kind) {
    case Box::Kind::Glyphs:
      out.push_back({Placed::What::Glyphs, b.text,
                     QRectF(o.x(), o.y() - b.ascent, b.width, b.ascent + b.descent)});
      return;
    case Box::Kind::Frac:
      out.push_back({Placed::What::FractionBar, QString(), b.rule.translated(o)});
      break;
    case Box::Kind::Fence:
      out.push_back({Placed::What::Fence, QString(b.open) + QString(b.close),
                     QRectF(o.x(), o.y() - b.ascent, b.width, b.ascent + b.descent)});
      break;
    case Box::Kind::Sqrt:
      out.push_back({Placed::What::Root, QString(),
                     QRectF(o.x(), o.y() - b.ascent, b.width, b.ascent + b.descent)});
      break;
    default:
      break;
  }
  for (size_t k = 0; k < b.kids.size(); ++k)
    if (b.kids[k]) collect(*b.kids[k], o + b.at[k], out);
}

QString describe(const Box& b) {
  auto kid = [&](size_t k) { return b.kids[k] ? describe(*b.kids[k]) : QString(); };
  switch (b.kind) {
    case Box::Kind::Glyphs:
      return b.text;
    case Box::Kind::Space:
      return QStringLiteral(" ");
    case Box::Kind::Row: {
      // Operators spaced as they are drawn (a unary minus hugs its operand), juxtaposed
      // factors separated by a space, a function's argument list not.
      QString s;
      const Box* prev = nullptr;
      for (size_t k = 0; k < b.kids.size(); ++k) {
        const Box& c = *b.kids[k];
        bool op = c.kind == Box::Kind::Glyphs && c.cls != Box::Class::Ord;
        bool prevOp = prev && prev->kind == Box::Kind::Glyphs && prev->cls != Box::Class::Ord;
        if (op && c.cls == Box::Class::Binary && (!prev || prevOp)) {
          s += c.text;  // unary
        } else if (op && c.cls == Box::Class::Punct) {
          s += c.text + QLatin1Char(' ');
        } else if (op) {
          s += QStringLiteral(" %1 ").arg(c.text);
        } else {
          QString d = describe(c);
          if (d.isEmpty()) continue;  // an empty group
          bool ordPrev = prev && !prevOp && prev->kind != Box::Kind::Space;
          if (ordPrev && c.kind != Box::Kind::Fence && c.kind != Box::Kind::Space) s += ' ';
          s += d;
        }
        prev = &c;
      }
      return s;
    }
    case Box::Kind::Frac:
      return QStringLiteral("(%1)/(%2)").arg(kid(0), kid(1));
    case Box::Kind::Scripts: {
      QString s = kid(0);
      if (b.kids[2]) s += QStringLiteral("_%1").arg(kid(2));
      if (b.kids[1]) s += QStringLiteral("^%1").arg(kid(1));
      return s;
    }
    case Box::Kind::Sqrt:
      return b.kids[1] ? QStringLiteral("root%1(%2)").arg(kid(1), kid(0))
                       : QStringLiteral("sqrt(%1)").arg(kid(0));
    case Box::Kind::Fence:
      return QString(b.open) + kid(0) + QString(b.close);
    case Box::Kind::Accent:
      return kid(0) + QString(static_cast<qsizetype>(b.dots), QChar('\''));
    case Box::Kind::Grid: {
      QStringList rows;
      for (int r = 0; r < b.rows; ++r) {
        QStringList cells;
        for (int c = 0; c < b.cols; ++c) cells << kid(static_cast<size_t>(r * b.cols + c));
        rows << cells.join(b.align ? QString() : QStringLiteral(", "));
      }
      return b.align ? rows.join('\n')
                     : QStringLiteral("[%1]").arg(rows.join(QStringLiteral("; ")));
    }
  }
  return QString();
}

}  // namespace acumen::ide::math
