#include "app/ide/icons.h"

#include <QPainter>
#include <QPainterPath>
#include <QPixmap>
#include <tuple>

namespace acumen::ide {
namespace {

QPixmap paint(DrawnIcon which, int px) {
  QPixmap pm(px, px);
  pm.fill(Qt::transparent);
  QPainter p(&pm);
  p.setRenderHint(QPainter::Antialiasing);
  p.scale(px / 16.0, px / 16.0);  // drawn on a 16x16 grid
  const QColor ink(0x30, 0x40, 0x60);
  QPen pen(ink, 1.4, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin);
  p.setPen(pen);
  switch (which) {
    case DrawnIcon::Home: {
      QPainterPath roof;
      roof.moveTo(1.5, 8);
      roof.lineTo(8, 2);
      roof.lineTo(14.5, 8);
      p.drawPath(roof);
      p.setBrush(QColor(0xe8, 0xd8, 0xa8));
      p.drawRect(QRectF(3.5, 7.5, 9, 6.5));
      p.setBrush(QColor(0x80, 0x50, 0x30));
      p.drawRect(QRectF(7, 10, 2.5, 4));
      break;
    }
    case DrawnIcon::FitScene: {
      const double a = 1.5, b = 14.5, l = 4;
      for (auto [x, y, dx, dy] : {std::tuple{a, a, 1, 1}, std::tuple{b, a, -1, 1},
                                  std::tuple{a, b, 1, -1}, std::tuple{b, b, -1, -1}}) {
        p.drawLine(QPointF(x, y), QPointF(x + dx * l, y));
        p.drawLine(QPointF(x, y), QPointF(x, y + dy * l));
      }
      // A small cube in the middle.
      p.setPen(QPen(ink, 1.0));
      p.setBrush(QColor(0x6a, 0x9a, 0xd8));
      p.drawRect(QRectF(5, 6.5, 5, 5));
      p.setBrush(QColor(0xa8, 0xc8, 0xf0));
      QPolygonF top{{5, 6.5}, {7, 4.5}, {12, 4.5}, {10, 6.5}};
      p.drawPolygon(top);
      p.setBrush(QColor(0x4a, 0x7a, 0xb8));
      QPolygonF side{{10, 6.5}, {12, 4.5}, {12, 9.5}, {10, 11.5}};
      p.drawPolygon(side);
      break;
    }
    case DrawnIcon::FilmStrip: {
      p.setBrush(QColor(0x40, 0x40, 0x40));
      p.setPen(Qt::NoPen);
      p.drawRoundedRect(QRectF(1, 3, 14, 10), 1, 1);
      p.setBrush(Qt::white);
      for (int i = 0; i < 5; ++i) {
        p.drawRect(QRectF(2 + i * 2.6, 3.8, 1.4, 1.2));
        p.drawRect(QRectF(2 + i * 2.6, 11, 1.4, 1.2));
      }
      p.setBrush(QColor(0x9a, 0xc8, 0xf0));
      p.drawRect(QRectF(2.5, 5.8, 5, 4.4));
      p.drawRect(QRectF(8.5, 5.8, 5, 4.4));
      break;
    }
  }
  return pm;
}

}  // namespace

QIcon drawnIcon(DrawnIcon which) {
  QIcon icon;
  for (int px : {16, 24, 32, 48}) icon.addPixmap(paint(which, px));
  return icon;
}

}  // namespace acumen::ide
