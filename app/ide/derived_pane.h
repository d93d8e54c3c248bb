// The Derived equations pane (issue 14 item 6): for every `implicit` and `lagrange` statement
// of the editor's model, as the last live check derived it, the mass matrix M, the forcing f
// (with `subject to` also c, J and gamma) and the solved unknowns typeset (formula_layout.h),
// "Copy as LaTeX" and "Copy as Acumen" (exactly what `acumen-cli derive [--latex]` prints), and
// a link to the statement. A system too large to typeset is shown by its size, with its text
// form (shared subexpressions named) one click away.
#pragma once

#include <QVector>
#include <QWidget>
#include <memory>
#include <vector>

#include "app/ide/derived_equations.h"
#include "app/ide/formula_layout.h"

class QLabel;
class QPlainTextEdit;
class QPushButton;
class QVBoxLayout;

namespace acumen::ide {

// One typeset formula; a click anywhere on it emits clicked().
class FormulaView : public QWidget {
  Q_OBJECT
 public:
  explicit FormulaView(QWidget* parent = nullptr);
  ~FormulaView() override;
  void setLatex(const QString& latex);
  QString latex() const { return m_latex; }
  QSize sizeHint() const override;
  QSize minimumSizeHint() const override { return sizeHint(); }
  // What is painted, in widget coordinates (glyph runs, fraction bars, fences, roots).
  std::vector<math::Placed> placed() const;
  QString description() const;  // a plain reading (math::describe)

 signals:
  void clicked();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void changeEvent(QEvent* event) override;

 private:
  void relayout();
  QFont mathFont() const;
  QPointF origin() const;

  QString m_latex;
  math::BoxPtr m_box;
  std::unique_ptr<math::Typesetter> m_typesetter;
};

class DerivedPane : public QWidget {
  Q_OBJECT
 public:
  explicit DerivedPane(QWidget* parent = nullptr);
  // The last check's systems. After a check with errors (`ok` false) the systems of the last
  // good check stay, marked as such.
  void setSystems(const QVector<DerivedInfo>& systems, bool ok);
  const QVector<DerivedInfo>& systems() const { return m_systems; }
  QString statusText() const;
  // Per system: its formula (null when too large to typeset), its header link, the size note
  // and the text form (hidden until "Show as text").
  FormulaView* formula(int k) const;
  QLabel* headerLabel(int k) const;
  QLabel* sizeLabel(int k) const;
  QPushButton* showTextButton(int k) const;
  QPlainTextEdit* textForm(int k) const;
  QPushButton* copyLatexButton(int k) const;
  QPushButton* copyAcumenButton(int k) const;

 signals:
  // Editor positions of the statement (select it).
  void statementActivated(int begin, int end);

 private:
  struct Card {
    QWidget* frame = nullptr;
    QLabel* header = nullptr;
    FormulaView* formula = nullptr;
    QLabel* size = nullptr;
    QPushButton* showText = nullptr;
    QPlainTextEdit* text = nullptr;
    QPushButton* copyLatex = nullptr;
    QPushButton* copyAcumen = nullptr;
  };
  void rebuild();
  void updateHeaders();
  Card makeCard(int k);

  QVector<DerivedInfo> m_systems;
  bool m_stale = false;  // the last check had errors
  bool m_everChecked = false;
  QLabel* m_status = nullptr;
  QWidget* m_cards = nullptr;
  QVBoxLayout* m_cardLayout = nullptr;
  std::vector<Card> m_cardWidgets;
};

}  // namespace acumen::ide
