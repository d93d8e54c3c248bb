// A horizontal header with a band above the section titles that spans each group of sections
// and names it (the Table's column group per run when comparing semantics, issue 14 item 4),
// tinted with the run's plot colour (PlotView::runColour). The model says which group a section
// belongs to through headerData(section, Horizontal, kGroupRole) (-1: none) and the group's
// label through kGroupLabelRole; without groups it is a plain QHeaderView.
#pragma once

#include <QHeaderView>
#include <QVector>

namespace acumen::ide {

class GroupedHeader : public QHeaderView {
  Q_OBJECT
 public:
  static constexpr int kGroupRole = Qt::UserRole + 40;
  static constexpr int kGroupLabelRole = Qt::UserRole + 41;

  explicit GroupedHeader(QWidget* parent = nullptr);
  // Re-reads the groups (after the model's sections changed) and resizes.
  void updateGroups();

  struct Group {
    int index = -1;
    QString label;
    int first = 0, last = 0;  // logical sections
    QRect band;               // the spanning band, in viewport coordinates (may be cut off)
  };
  QVector<Group> groups() const;
  int bandHeight() const;
  QSize sizeHint() const override;

 protected:
  void paintSection(QPainter* painter, const QRect& rect, int logicalIndex) const override;

 private:
  int groupOf(int section) const;
  bool grouped() const;
};

}  // namespace acumen::ide
