#include "app/ide/grouped_header.h"

#include <QPainter>

#include "app/ide/plot_view.h"

namespace acumen::ide {

GroupedHeader::GroupedHeader(QWidget* parent) : QHeaderView(Qt::Horizontal, parent) {
  auto regroup = [this] { updateGroups(); };
  connect(this, &QHeaderView::sectionCountChanged, this, regroup);
}

int GroupedHeader::groupOf(int section) const {
  if (!model() || section < 0 || section >= count()) return -1;
  QVariant v = model()->headerData(section, Qt::Horizontal, kGroupRole);
  return v.isValid() ? v.toInt() : -1;
}

bool GroupedHeader::grouped() const {
  return count() > 0 && groupOf(0) >= 0;
}

int GroupedHeader::bandHeight() const {
  return fontMetrics().height() + 8;
}

QSize GroupedHeader::sizeHint() const {
  QSize s = QHeaderView::sizeHint();
  if (grouped()) s.rheight() += bandHeight();
  return s;
}

void GroupedHeader::updateGroups() {
  updateGeometry();
  // The view lays out its viewport below the header's new height.
  if (auto* view = qobject_cast<QAbstractItemView*>(parentWidget())) view->doItemsLayout();
  viewport()->update();
}

QVector<GroupedHeader::Group> GroupedHeader::groups() const {
  QVector<Group> out;
  for (int s = 0; s < count(); ++s) {
    int g = groupOf(s);
    if (g < 0) continue;
    if (out.isEmpty() || out.back().index != g) {
      Group grp;
      grp.index = g;
      grp.label = model()->headerData(s, Qt::Horizontal, kGroupLabelRole).toString();
      grp.first = grp.last = s;
      out.push_back(grp);
    }
    out.back().last = s;
  }
  for (Group& g : out) {
    int x0 = sectionViewportPosition(g.first);
    int x1 = sectionViewportPosition(g.last) + sectionSize(g.last);
    g.band = QRect(x0, 0, x1 - x0, bandHeight());
  }
  return out;
}

void GroupedHeader::paintSection(QPainter* painter, const QRect& rect, int logicalIndex) const {
  int g = groupOf(logicalIndex);
  if (g < 0) {
    QHeaderView::paintSection(painter, rect, logicalIndex);
    return;
  }
  int band = bandHeight();
  painter->save();
  QHeaderView::paintSection(painter, rect.adjusted(0, band, 0, 0), logicalIndex);
  painter->restore();

  // This section's part of the group's band; the label is centred on the visible part of the
  // whole span, so each section paints its slice of one label.
  int first = logicalIndex, last = logicalIndex;
  while (first > 0 && groupOf(first - 1) == g) --first;
  while (last + 1 < count() && groupOf(last + 1) == g) ++last;
  int x0 = sectionViewportPosition(first);
  int x1 = sectionViewportPosition(last) + sectionSize(last);
  QRect span = QRect(x0, rect.top(), x1 - x0, band)
                   .intersected(QRect(0, rect.top(), viewport()->width(), band));
  QRect slice(rect.left(), rect.top(), rect.width(), band);
  painter->save();
  painter->setClipRect(slice);
  QColor c = PlotView::runColour(g);
  QColor tint = c;
  tint.setAlpha(70);
  painter->fillRect(slice, palette().color(QPalette::Button));
  painter->fillRect(slice, tint);
  painter->fillRect(QRect(slice.left(), slice.bottom() - 2, slice.width(), 3), c);  // underline
  painter->setPen(palette().color(QPalette::Mid));
  if (logicalIndex == first) painter->drawLine(slice.topLeft(), slice.bottomLeft());
  if (logicalIndex == last) painter->drawLine(slice.topRight(), slice.bottomRight());
  QFont f = painter->font();
  f.setBold(true);
  painter->setFont(f);
  painter->setPen(palette().color(QPalette::ButtonText));
  QString label = model()->headerData(logicalIndex, Qt::Horizontal, kGroupLabelRole).toString();
  painter->drawText(span.adjusted(6, 0, -6, -2), Qt::AlignCenter,
                    painter->fontMetrics().elidedText(label, Qt::ElideRight, span.width() - 12));
  painter->restore();
}

}  // namespace acumen::ide
