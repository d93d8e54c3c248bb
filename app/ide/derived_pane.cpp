#include "app/ide/derived_pane.h"

#include <QApplication>
#include <QClipboard>
#include <QEvent>
#include <QFontDatabase>
#include <QFrame>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QMouseEvent>
#include <QPainter>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>
#include <cmath>

namespace acumen::ide {

namespace {
constexpr int kMargin = 10;

QString count(double n) {
  return QLocale().toString(static_cast<qlonglong>(std::llround(n)));
}
}  // namespace

// --- FormulaView ----------------------------------------------------------------------------

FormulaView::FormulaView(QWidget* parent) : QWidget(parent) {
  setCursor(Qt::PointingHandCursor);
  setSizePolicy(QSizePolicy::Fixed, QSizePolicy::Fixed);
  setBackgroundRole(QPalette::Base);
  setAutoFillBackground(true);
}

FormulaView::~FormulaView() = default;

QFont FormulaView::mathFont() const {
  QFont f = font();
  f.setFamilies({QStringLiteral("DejaVu Serif"), QStringLiteral("Latin Modern Roman"),
                 QStringLiteral("serif")});
  f.setStyleHint(QFont::Serif);
  QFontInfo info(font());
  f.setPixelSize(std::max(12, static_cast<int>(std::lround(info.pixelSize() * 1.35))));
  return f;
}

void FormulaView::setLatex(const QString& latex) {
  m_latex = latex;
  m_box = math::parseLatex(latex);
  relayout();
}

void FormulaView::relayout() {
  m_typesetter = std::make_unique<math::Typesetter>(mathFont());
  if (m_box) m_typesetter->layout(*m_box);
  setAccessibleDescription(description());
  updateGeometry();
  update();
}

QSize FormulaView::sizeHint() const {
  if (!m_box) return QSize(2 * kMargin, 2 * kMargin);
  return QSize(static_cast<int>(std::ceil(m_box->width)) + 2 * kMargin,
               static_cast<int>(std::ceil(m_box->ascent + m_box->descent)) + 2 * kMargin);
}

QPointF FormulaView::origin() const {
  return QPointF(kMargin, kMargin + (m_box ? m_box->ascent : 0));
}

std::vector<math::Placed> FormulaView::placed() const {
  std::vector<math::Placed> out;
  if (m_box) m_typesetter->collect(*m_box, origin(), out);
  return out;
}

QString FormulaView::description() const {
  return m_box ? math::describe(*m_box) : QString();
}

void FormulaView::paintEvent(QPaintEvent*) {
  if (!m_box) return;
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setRenderHint(QPainter::TextAntialiasing, true);
  m_typesetter->paint(p, *m_box, origin(), palette().color(QPalette::Text));
}

void FormulaView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::LeftButton) emit clicked();
  QWidget::mousePressEvent(event);
}

void FormulaView::changeEvent(QEvent* event) {
  if (event->type() == QEvent::FontChange) relayout();
  QWidget::changeEvent(event);
}

// --- DerivedPane ----------------------------------------------------------------------------

DerivedPane::DerivedPane(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(4, 4, 4, 4);
  m_status = new QLabel;
  m_status->setWordWrap(true);
  outer->addWidget(m_status);
  auto* scroll = new QScrollArea;
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  m_cards = new QWidget;
  m_cardLayout = new QVBoxLayout(m_cards);
  m_cardLayout->setContentsMargins(0, 0, 0, 0);
  m_cardLayout->addStretch(1);
  scroll->setWidget(m_cards);
  outer->addWidget(scroll, 1);
  m_status->setText(
      tr("The equations derived from `implicit` and `lagrange` statements appear "
         "here after the model is checked."));
}

void DerivedPane::setSystems(const QVector<DerivedInfo>& systems, bool ok) {
  m_everChecked = true;
  m_stale = !ok;
  if (ok) {
    // The same equations (typing elsewhere in the file): keep the cards (and an open text
    // form), only the positions move.
    bool same = systems.size() == m_systems.size();
    for (qsizetype k = 0; same && k < systems.size(); ++k)
      same = systems[k].latex == m_systems[k].latex && systems[k].acumen == m_systems[k].acumen &&
             systems[k].operations == m_systems[k].operations;
    bool rebuildNeeded = !same;
    m_systems = systems;
    if (rebuildNeeded) rebuild();
  }
  updateHeaders();
}

QString DerivedPane::statusText() const {
  return m_status->text();
}

void DerivedPane::updateHeaders() {
  if (!m_everChecked) return;
  if (m_systems.isEmpty()) {
    m_status->setText(m_stale ? tr("The model has errors: nothing is derived until they are fixed.")
                              : tr("No implicit or lagrange statement in this model."));
  } else {
    QString n = m_systems.size() == 1 ? tr("1 system") : tr("%1 systems").arg(m_systems.size());
    m_status->setText(m_stale ? tr("The model has errors: %1 from the last check without "
                                   "errors.")
                                    .arg(n)
                              : tr("%1 derived by the symbolic pass (as acumen-cli derive "
                                   "prints them). Click a system to select its statement.")
                                    .arg(n));
  }
  for (size_t k = 0; k < m_cardWidgets.size(); ++k) {
    const DerivedInfo& d = m_systems[static_cast<qsizetype>(k)];
    m_cardWidgets[k].header->setText(
        tr("<b>%1</b>, <a href=\"#\">line %2</a>: %3 for %4")
            .arg(d.className.toHtmlEscaped())
            .arg(d.line)
            .arg(d.lagrange ? tr("lagrange, M(q) q'' = f(q, q')") : tr("implicit, M u = f"))
            .arg(d.unknowns.toHtmlEscaped()));
    m_cardWidgets[k].frame->setEnabled(!m_stale);
  }
}

DerivedPane::Card DerivedPane::makeCard(int k) {
  const DerivedInfo& d = m_systems[k];
  Card c;
  auto* frame = new QFrame;
  frame->setFrameShape(QFrame::StyledPanel);
  c.frame = frame;
  auto* v = new QVBoxLayout(frame);
  auto* top = new QHBoxLayout;
  c.header = new QLabel;
  c.header->setTextInteractionFlags(Qt::LinksAccessibleByMouse);
  auto activate = [this, k] {
    const DerivedInfo& s = m_systems[k];
    emit statementActivated(s.begin, s.end);
  };
  connect(c.header, &QLabel::linkActivated, this, activate);
  top->addWidget(c.header, 1);
  c.copyLatex = new QPushButton(tr("Copy as LaTeX"));
  c.copyAcumen = new QPushButton(tr("Copy as Acumen"));
  top->addWidget(c.copyLatex);
  top->addWidget(c.copyAcumen);
  v->addLayout(top);
  connect(c.copyLatex, &QPushButton::clicked, this,
          [this, k] { QApplication::clipboard()->setText(m_systems[k].latex); });
  connect(c.copyAcumen, &QPushButton::clicked, this,
          [this, k] { QApplication::clipboard()->setText(m_systems[k].acumen); });
  c.copyLatex->setEnabled(d.typeset());
  c.copyAcumen->setEnabled(!d.acumen.isEmpty());
  if (!d.typeset()) c.copyLatex->setToolTip(tr("Too large to typeset; copy the text form."));

  if (d.typeset()) {
    c.formula = new FormulaView;
    c.formula->setLatex(d.latex);
    connect(c.formula, &FormulaView::clicked, this, activate);
    v->addWidget(c.formula);
  } else {
    // A huge derive: its size, and the text form on demand (never typeset: it would take
    // long and nobody reads a formula of this size).
    c.size = new QLabel;
    c.size->setWordWrap(true);
    c.size->setText(
        d.acumen.isEmpty()
            ? tr("Too large to show: %1 operations written out, %2 with shared "
                 "subexpressions named (the pane shows up to %3 as text). Use acumen-cli derive.")
                  .arg(count(d.operations), count(d.textOperations), count(kTextOperationLimit))
            : tr("Too large to typeset: %1 operations written out (the pane typesets up to %2). "
                 "The text form names shared subexpressions: %3 operations.")
                  .arg(count(d.operations), count(kTypesetOperationLimit),
                       count(d.textOperations)));
    v->addWidget(c.size);
    if (!d.acumen.isEmpty()) {
      c.showText = new QPushButton(tr("Show as text"));
      c.text = new QPlainTextEdit;
      c.text->setReadOnly(true);
      c.text->setLineWrapMode(QPlainTextEdit::NoWrap);
      c.text->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
      c.text->setMinimumHeight(200);
      c.text->hide();
      auto* row = new QHBoxLayout;
      row->addWidget(c.showText);
      row->addStretch(1);
      v->addLayout(row);
      v->addWidget(c.text);
      QPlainTextEdit* text = c.text;
      QPushButton* button = c.showText;
      connect(c.showText, &QPushButton::clicked, this, [this, k, text, button] {
        if (text->isHidden()) {
          if (text->document()->isEmpty()) text->setPlainText(m_systems[k].acumen);
          text->show();
          button->setText(tr("Hide text"));
        } else {
          text->hide();
          button->setText(tr("Show as text"));
        }
      });
    }
  }
  return c;
}

void DerivedPane::rebuild() {
  for (Card& c : m_cardWidgets) delete c.frame;
  m_cardWidgets.clear();
  for (int k = 0; k < m_systems.size(); ++k) {
    Card c = makeCard(k);
    m_cardLayout->insertWidget(k, c.frame);
    c.frame->show();  // at once, not when the layout gets round to it
    m_cardWidgets.push_back(c);
  }
}

FormulaView* DerivedPane::formula(int k) const {
  return k < static_cast<int>(m_cardWidgets.size()) ? m_cardWidgets[static_cast<size_t>(k)].formula
                                                    : nullptr;
}
QLabel* DerivedPane::headerLabel(int k) const {
  return k < static_cast<int>(m_cardWidgets.size()) ? m_cardWidgets[static_cast<size_t>(k)].header
                                                    : nullptr;
}
QLabel* DerivedPane::sizeLabel(int k) const {
  return k < static_cast<int>(m_cardWidgets.size()) ? m_cardWidgets[static_cast<size_t>(k)].size
                                                    : nullptr;
}
QPushButton* DerivedPane::showTextButton(int k) const {
  return k < static_cast<int>(m_cardWidgets.size()) ? m_cardWidgets[static_cast<size_t>(k)].showText
                                                    : nullptr;
}
QPlainTextEdit* DerivedPane::textForm(int k) const {
  return k < static_cast<int>(m_cardWidgets.size()) ? m_cardWidgets[static_cast<size_t>(k)].text
                                                    : nullptr;
}
QPushButton* DerivedPane::copyLatexButton(int k) const {
  return k < static_cast<int>(m_cardWidgets.size())
             ? m_cardWidgets[static_cast<size_t>(k)].copyLatex
             : nullptr;
}
QPushButton* DerivedPane::copyAcumenButton(int k) const {
  return k < static_cast<int>(m_cardWidgets.size())
             ? m_cardWidgets[static_cast<size_t>(k)].copyAcumen
             : nullptr;
}

}  // namespace acumen::ide
