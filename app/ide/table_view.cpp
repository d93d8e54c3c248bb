#include "app/ide/table_view.h"

#include <QFontDatabase>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSaveFile>
#include <QTableView>
#include <QVBoxLayout>

#include "app/ide/grouped_header.h"
#include "app/ide/run_controller.h"

namespace acumen::ide {

TraceTableModel::TraceTableModel(RunController* runner, QObject* parent)
    : QAbstractTableModel(parent), m_runner(runner) {
  m_runs.push_back(Run{QString(), runner});
}

int TraceTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : m_rows;
}

int TraceTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : m_columns;
}

bool TraceTableModel::locate(int section, int& run, int& column) const {
  if (section < 0) return false;
  if (!comparing()) {
    run = 0;
    column = section;
    return section < m_runs[0].columns;
  }
  for (size_t k = 0; k < m_runs.size(); ++k) {
    int width = m_runs[k].columns + 1;  // its time, then its columns
    if (section < width) {
      run = static_cast<int>(k);
      column = section - 1;
      return true;
    }
    section -= width;
  }
  return false;
}

int TraceTableModel::groupOf(int section) const {
  int run = -1, column = 0;
  return comparing() && locate(section, run, column) ? run : -1;
}

QString TraceTableModel::groupLabel(int group) const {
  return comparing() && group >= 0 && group < static_cast<int>(m_runs.size())
             ? m_runs[static_cast<size_t>(group)].label
             : QString();
}

QVariant TraceTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= m_rows || index.column() >= m_columns) return {};
  if (role == Qt::TextAlignmentRole) return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role != Qt::DisplayRole && role != Qt::ToolTipRole) return {};
  int run = 0, column = 0;
  if (!locate(index.column(), run, column)) return {};
  const Run& R = m_runs[static_cast<size_t>(run)];
  RunData::Reader r(R.runner->data());
  if (!r || index.row() >= std::min(R.rows, r->rowCount()) || column >= r->columnCount())
    return {};  // a shorter run (or one that ended at an error): no cell
  if (column < 0) {
    if (role == Qt::ToolTipRole) return tr("time (%1)").arg(R.label);
    return QString::number(r->time(index.row()), 'g', 10);
  }
  if (role == Qt::ToolTipRole)
    return comparing() ? QStringLiteral("%1 (%2)").arg(r->column(column).name, R.label)
                       : r->column(column).name;
  return r->text(index.row(), column);
}

QVariant TraceTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (o == Qt::Horizontal && role == GroupedHeader::kGroupRole) return groupOf(section);
  if (o == Qt::Horizontal && role == GroupedHeader::kGroupLabelRole)
    return groupLabel(groupOf(section));
  if (role != Qt::DisplayRole) return QAbstractTableModel::headerData(section, o, role);
  if (o == Qt::Horizontal) {
    int run = 0, column = 0;
    if (!locate(section, run, column)) return {};
    if (column < 0) return tr("time");
    RunData::Reader r(m_runs[static_cast<size_t>(run)].runner->data());
    if (!r || column >= r->columnCount()) return {};
    return r->column(column).name;
  }
  if (comparing()) return section;  // each run has its own times: the row is the output row
  RunData::Reader r(m_runner->data());
  if (!r || section < 0 || section >= std::min(m_rows, r->rowCount())) return {};
  return QString::number(r->time(section), 'g', 10);
}

void TraceTableModel::setComparison(const QString& mainLabel,
                                    const QVector<QPair<QString, const RunController*>>& others) {
  beginResetModel();
  m_runs.resize(1);
  m_runs[0] = Run{mainLabel, m_runner};
  for (const auto& [label, runner] : others) m_runs.push_back(Run{label, runner});
  m_rows = m_columns = 0;
  endResetModel();
  refresh();
}

void TraceTableModel::refresh() {
  // What each run has now; the sections follow.
  std::vector<std::pair<int, int>> now;  // rows, columns
  for (const Run& run : m_runs) {
    RunData::Reader r(run.runner->data());
    now.push_back(r ? std::make_pair(r->rowCount(), r->columnCount()) : std::make_pair(0, 0));
  }
  int rows = 0, cols = 0;
  bool shrunk = false, widened = false;
  for (size_t k = 0; k < m_runs.size(); ++k) {
    rows = std::max(rows, now[k].first);
    cols += now[k].second + (comparing() ? 1 : 0);
    shrunk = shrunk || now[k].first < m_runs[k].rows || now[k].second < m_runs[k].columns;
    widened = widened || now[k].second > m_runs[k].columns;
  }
  auto commit = [&] {
    for (size_t k = 0; k < m_runs.size(); ++k) {
      m_runs[k].rows = now[k].first;
      m_runs[k].columns = now[k].second;
    }
  };
  // Cleared, or (comparing) a run's columns grew in the middle of the sections: start over.
  if (shrunk || (widened && comparing())) {
    beginResetModel();
    commit();
    m_rows = rows;
    m_columns = cols;
    endResetModel();
    return;
  }
  if (cols > m_columns) {
    beginInsertColumns({}, m_columns, cols - 1);
    m_columns = cols;
    commit();
    endInsertColumns();
  }
  commit();
  if (rows > m_rows) {
    beginInsertRows({}, m_rows, rows - 1);
    m_rows = rows;
    endInsertRows();
  } else if (comparing() && m_rows > 0) {
    // A shorter run's new rows fill cells of rows already shown.
    emit dataChanged(index(0, 0), index(m_rows - 1, m_columns - 1));
  }
}

TableView::TableView(RunController* runner, QWidget* parent) : QWidget(parent), m_runner(runner) {
  m_model = new TraceTableModel(runner, this);
  m_view = new QTableView;
  m_view->setModel(m_model);
  m_header = new GroupedHeader(m_view);
  m_view->setHorizontalHeader(m_header);
  m_header->setSectionsClickable(true);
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

void TableView::setComparison(const QString& mainLabel,
                              const QVector<QPair<QString, const RunController*>>& others) {
  m_model->setComparison(mainLabel, others);
  m_header->updateGroups();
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
