// The core headers come before any Qt header (Qt's `slots` macro, see engine_session.cpp).
#include "app/ide/event_log.h"

#include "app/ide/event_inspector.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QTableView>
#include <QVBoxLayout>

#include "app/ide/run_controller.h"

namespace acumen::ide {

EventTableModel::EventTableModel(RunController* runner, QObject* parent)
    : QAbstractTableModel(parent), m_runner(runner) {}

int EventTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : m_rows;
}

int EventTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant EventTableModel::headerData(int section, Qt::Orientation o, int role) const {
  if (role != Qt::DisplayRole) return {};
  if (o == Qt::Vertical) return section + 1;
  switch (section) {
    case Time:
      return tr("Time");
    case Object:
      return tr("Object");
    case Guard:
      return tr("Guard or case that fired");
    case Assignments:
      return tr("Assignments (before \u2192 after)");
  }
  return {};
}

long long EventTableModel::eventAt(int row) const {
  if (row < 0 || row >= m_rows) return -1;
  return m_filtered ? m_map[size_t(row)] : row;
}

int EventTableModel::rowOfEvent(size_t event) const {
  if (!m_filtered) return event < size_t(m_rows) ? int(event) : -1;
  auto it = std::lower_bound(m_map.begin(), m_map.end(), uint32_t(event));
  return it != m_map.end() && *it == event ? int(it - m_map.begin()) : -1;
}

QVariant EventTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || (role != Qt::DisplayRole && role != Qt::ToolTipRole)) return {};
  long long i = eventAt(index.row());
  RunData::Reader r(m_runner->data());
  const EventLog* log = r ? r->events() : nullptr;
  if (i < 0 || !log || size_t(i) >= log->size()) return {};
  const EventLog::Event& e = log->event(size_t(i));
  switch (index.column()) {
    case Time:
      return QString::number(e.time, 'g', 10);
    case Object:
      return log->objectName(e.object);
    case Guard: {
      const EventLog::Guard* g = log->guard(e.guard);
      if (!g) return tr("(no guard)");
      return tr("line %1: %2").arg(g->line).arg(g->text);
    }
    case Assignments:  // readable in the cell, every digit in the tooltip
      return log->assignmentsText(e, role == Qt::ToolTipRole ? 0 : kShownDigits);
  }
  return {};
}

bool EventTableModel::passes(const EventLog& log, size_t i) const {
  const EventLog::Event& e = log.event(i);
  if (!m_object.isEmpty() && log.objectName(e.object) != m_object) return false;
  if (!m_class.isEmpty() && log.className(e.object) != m_class) return false;
  return true;
}

void EventTableModel::refresh() {
  RunData::Reader r(m_runner->data());
  const EventLog* log = r ? r->events() : nullptr;
  size_t n = log ? log->size() : 0;
  if (n < m_seen) {  // a new run
    beginResetModel();
    m_seen = 0;
    m_rows = 0;
    m_map.clear();
    endResetModel();
  }
  if (n == m_seen) return;
  int rows = m_rows;
  std::vector<uint32_t> add;
  if (m_filtered) {
    for (size_t i = m_seen; i < n; ++i)
      if (passes(*log, i)) add.push_back(uint32_t(i));
    rows += int(add.size());
  } else {
    rows = int(n);
  }
  m_seen = n;
  if (rows == m_rows) return;
  beginInsertRows({}, m_rows, rows - 1);
  m_map.insert(m_map.end(), add.begin(), add.end());
  m_rows = rows;
  endInsertRows();
}

void EventTableModel::setFilter(const QString& object, const QString& cls) {
  beginResetModel();
  m_object = object;
  m_class = cls;
  m_filtered = !object.isEmpty() || !cls.isEmpty();
  m_map.clear();
  m_seen = 0;
  m_rows = 0;
  {
    RunData::Reader r(m_runner->data());
    const EventLog* log = r ? r->events() : nullptr;
    size_t n = log ? log->size() : 0;
    if (m_filtered) {
      for (size_t i = 0; i < n; ++i)
        if (passes(*log, i)) m_map.push_back(uint32_t(i));
      m_rows = int(m_map.size());
    } else {
      m_rows = int(n);
    }
    m_seen = n;
  }
  endResetModel();
}

EventInspector::EventInspector(RunController* runner, QWidget* parent)
    : QWidget(parent), m_runner(runner) {
  m_model = new EventTableModel(runner, this);
  m_table = new QTableView;
  m_table->setModel(m_model);
  m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_table->setSelectionMode(QAbstractItemView::SingleSelection);
  m_table->setWordWrap(false);
  m_table->verticalHeader()->setSectionResizeMode(QHeaderView::Fixed);  // no per-row sizing
  m_table->verticalHeader()->setDefaultSectionSize(m_table->fontMetrics().height() + 4);
  m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  m_table->horizontalHeader()->setStretchLastSection(true);
  m_table->setColumnWidth(EventTableModel::Time, 90);
  m_table->setColumnWidth(EventTableModel::Object, 130);
  m_table->setColumnWidth(EventTableModel::Guard, 260);
  m_filter = new QComboBox;
  m_filter->addItem(tr("All objects"));
  m_filter->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  m_filter->setToolTip(tr("Show the events of one object or of one class"));
  m_summary = new QLabel(tr("No events yet"));
  m_warnings = new QLabel;
  m_warnings->setWordWrap(true);
  m_warnings->setStyleSheet(QStringLiteral("color: #b00000"));
  m_warnings->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_warnings->hide();
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(2, 2, 2, 2);
  bar->addWidget(new QLabel(tr("Show:")));
  bar->addWidget(m_filter);
  bar->addWidget(m_summary, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addLayout(bar);
  layout->addWidget(m_warnings);
  layout->addWidget(m_table, 1);

  connect(m_filter, &QComboBox::currentIndexChanged, this, [this](int i) {
    QString kind = m_filter->itemData(i, Qt::UserRole + 1).toString();
    QString value = m_filter->itemData(i).toString();
    m_model->setFilter(kind == QLatin1String("object") ? value : QString(),
                       kind == QLatin1String("class") ? value : QString());
    refresh();  // the summary counts what is shown
  });
  connect(m_table, &QTableView::clicked, this,
          [this](const QModelIndex& index) { activateRow(index.row()); });
  connect(m_table->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& index) {
            if (index.isValid()) activateRow(index.row());
          });
}

void EventInspector::activateRow(int row) {
  long long i = m_model->eventAt(row);
  if (i < 0) return;
  double time = 0;
  unsigned begin = 0, end = 0;
  {
    RunData::Reader r(m_runner->data());
    const EventLog* log = r ? r->events() : nullptr;
    if (!log || size_t(i) >= log->size()) return;
    const EventLog::Event& e = log->event(size_t(i));
    time = e.time;
    if (const EventLog::Guard* g = log->guard(e.guard)) {
      begin = g->range.begin;
      end = g->range.end;
    } else if (e.assignmentCount > 0) {
      begin = log->assignment(e.firstAssignment).range.begin;
      end = log->assignment(e.firstAssignment).range.end;
    }
  }
  emit eventActivated(time, begin, end);
}

void EventInspector::updateFilterChoices() {
  RunData::Reader r(m_runner->data());
  const EventLog* log = r ? r->events() : nullptr;
  if (!log) return;
  const auto& objects = log->objects();
  for (; m_objectsListed < objects.size(); ++m_objectsListed) {
    uint32_t o = objects[m_objectsListed];
    QString cls = log->className(o);
    if (m_filter->findData(cls, Qt::UserRole) < 0 ||
        m_filter->itemData(m_filter->findData(cls, Qt::UserRole), Qt::UserRole + 1) !=
            QStringLiteral("class")) {
      m_filter->addItem(tr("class %1").arg(cls), cls);
      m_filter->setItemData(m_filter->count() - 1, QStringLiteral("class"), Qt::UserRole + 1);
    }
    m_filter->addItem(log->objectName(o), log->objectName(o));
    m_filter->setItemData(m_filter->count() - 1, QStringLiteral("object"), Qt::UserRole + 1);
  }
}

void EventInspector::refresh() {
  {
    RunData::Reader r(m_runner->data());
    const EventLog* log = r ? r->events() : nullptr;
    if (!log || log->size() < size_t(m_model->rowCount()) ||
        (log->objects().size() < m_objectsListed)) {
      // A new run: forget the old choices.
      m_objectsListed = 0;
      m_warningsShown = 0;
    }
  }
  if (m_objectsListed == 0 && m_filter->count() > 1) {
    QSignalBlocker block(m_filter);
    while (m_filter->count() > 1) m_filter->removeItem(1);
    m_filter->setCurrentIndex(0);
    m_model->setFilter({}, {});
  }
  m_model->refresh();
  updateFilterChoices();
  RunData::Reader r(m_runner->data());
  const EventLog* log = r ? r->events() : nullptr;
  size_t n = log ? log->size() : 0;
  m_summary->setText(n == 0 ? tr("No events yet")
                            : tr("%1 events, %2 shown").arg(n).arg(m_model->rowCount()));
  if (log && log->warnings().size() != m_warningsShown) {
    m_warningsShown = log->warnings().size();
    QStringList lines;
    for (const EventLog::Warning& w : log->warnings()) lines << QStringLiteral("\u26a0 ") + w.text;
    m_warnings->setText(lines.join(QLatin1Char('\n')));
    m_warnings->setVisible(!lines.isEmpty());
  } else if (!log || log->warnings().empty()) {
    m_warnings->hide();
    m_warningsShown = 0;
  }
}

}  // namespace acumen::ide
