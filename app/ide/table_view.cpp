#include "app/ide/table_view.h"

#include <QFontDatabase>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSaveFile>
#include <QTableView>
#include <QVBoxLayout>

#include "app/ide/run_controller.h"

namespace acumen::ide {

TraceTableModel::TraceTableModel(RunController* runner, QObject* parent)
    : QAbstractTableModel(parent), m_runner(runner) {}

int TraceTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : m_rows;
}

int TraceTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : m_columns;
}

QVariant TraceTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= m_rows || index.column() >= m_columns) return {};
  if (role == Qt::TextAlignmentRole) return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole && role != Qt::ToolTipRole) return {};
  RunData::Reader r(m_runner->data());
  if (!r || index.row() >= r->rowCount() || index.column() >= r->columnCount()) return {};
  if (role == Qt::ToolTipRole) return r->column(index.column()).name;
  return r->text(index.row(), index.column());
}

QVariant TraceTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, o, role);
  RunData::Reader r(m_runner->data());
  if (o == Qt::Horizontal) {
    if (!r || section < 0 || section >= std::min(m_columns, r->columnCount())) return {};
    return r->column(section).name;
  }
  if (!r || section < 0 || section >= std::min(m_rows, r->rowCount())) return {};
  return QString::number(r->time(section), 'g', 10);
}

void TraceTableModel::refresh() {
  int rows = 0, cols = 0;
  {
    RunData::Reader r(m_runner->data());
    if (r) {
      rows = r->rowCount();
      cols = r->columnCount();
    }
  }
  if (rows < m_rows || cols < m_columns) {  // cleared: start over
    beginResetModel();
    m_rows = rows;
    m_columns = cols;
    endResetModel();
    return;
  }
  if (cols > m_columns) {
    beginInsertColumns({}, m_columns, cols - 1);
    m_columns = cols;
    endInsertColumns();
  }
  if (rows > m_rows) {
    beginInsertRows({}, m_rows, rows - 1);
    m_rows = rows;
    endInsertRows();
  }
}

TableView::TableView(RunController* runner, QWidget* parent) : QWidget(parent), m_runner(runner) {
  m_model = new TraceTableModel(runner, this);
  m_view = new QTableView;
  m_view->setModel(m_model);
  m_view->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  m_view->horizontalHeader()->setDefaultSectionSize(150);
  m_view->verticalHeader()->setDefaultSectionSize(m_view->fontMetrics().height() + 4);
  m_view->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);
  m_view->setAlternatingRowColors(true);
  m_view->setWordWrap(false);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* note =
      new QLabel(tr("One row per output row; the row header is the time. "
                    "File > Export Table saves it."));
  note->setStyleSheet(QStringLiteral("color: #808080"));
  layout->addWidget(m_view, 1);
  layout->addWidget(note);
}

void TableView::refresh() {
  m_model->refresh();
}

bool TableView::exportTo(const QString& path, char sep, QString* error) const {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) {
    if (error) *error = f.errorString();
    return false;
  }
  auto cell = [sep](QString s) {
    if (sep == ',' && (s.contains(QLatin1Char(',')) || s.contains(QLatin1Char('"')))) {
      s.replace(QLatin1String("\""), QLatin1String("\"\""));
      s = QLatin1Char('"') + s + QLatin1Char('"');
    }
    return s;
  };
  {
    RunData::Reader r(m_runner->data());
    if (r) {
      QByteArray line;
      int cols = r->columnCount();
      // 11.9: headers first; in the tab format every cell, the last one too, ends with a tab.
      for (int c = 0; c < cols; ++c) {
        line += cell(r->column(c).name).toUtf8();
        if (sep == '\t' || c + 1 < cols) line += sep;
      }
      line += '\n';
      f.write(line);
      for (int row = 0; row < r->rowCount(); ++row) {
        line.clear();
        for (int c = 0; c < cols; ++c) {
          line += cell(r->text(row, c)).toUtf8();
          if (sep == '\t' || c + 1 < cols) line += sep;
        }
        line += '\n';
        f.write(line);
      }
    }
  }
  if (!f.commit()) {
    if (error) *error = f.errorString();
    return false;
  }
  return true;
}

}  // namespace acumen::ide
