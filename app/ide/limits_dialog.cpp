// Model > Limits... (limits_dialog.h). The core headers come before any Qt header: Qt's
// `slots` macro would rewrite Store::slots.
#include "core/sim/limits.h"
#include "core/sim/pipeline.h"

#include "app/ide/limits_dialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

namespace acumen::ide {

namespace {

QString key(const sim::LimitInfo& l) {
  return QStringLiteral("limits/") + QString::fromUtf8(l.name);
}

uint64_t defaultValue(const sim::LimitInfo& l) {
  return l.get(FrontEndOptions{}, sim::RunLimits{});
}

// A saved value within the limit's range, else the default (a settings file edited by hand).
uint64_t savedValue(const QSettings& s, const sim::LimitInfo& l) {
  bool ok = false;
  const qulonglong v = s.value(key(l)).toULongLong(&ok);
  return ok && v >= 1 && v <= l.max ? v : defaultValue(l);
}

}  // namespace

void applyLimitSettings(FrontEndOptions& frontEnd, sim::RunLimits& run) {
  QSettings s;
  for (const sim::LimitInfo& l : sim::limitTable()) l.set(frontEnd, run, savedValue(s, l));
}

LimitsDialog::LimitsDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Limits"));
  auto* top = new QVBoxLayout(this);
  auto* intro = new QLabel(
      tr("Bounds that stop a run (or a check) with an error instead of letting it grow without "
         "end. They apply to every run, check and sweep of this window and are kept for the next "
         "session. An error names the limit it reached; <tt>acumen-cli run --NAME N</tt> sets "
         "the same limit on the command line."),
      this);
  intro->setWordWrap(true);
  top->addWidget(intro);
  auto* form = new QFormLayout;
  QSettings s;
  for (const sim::LimitInfo& l : sim::limitTable()) {
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(QString::fromUtf8(l.name));
    box->setDecimals(0);  // whole numbers; a double holds every one up to 2^53 exactly
    box->setRange(1, static_cast<double>(l.max));
    box->setValue(static_cast<double>(savedValue(s, l)));
    box->setToolTip(tr("%1 (default %2)")
                        .arg(QString::fromUtf8(l.what))
                        .arg(static_cast<qulonglong>(defaultValue(l))));
    box->setMinimumWidth(fontMetrics().horizontalAdvance(QStringLiteral("0")) * 20);
    form->addRow(tr("%1 (%2):").arg(tr(l.label), QString::fromUtf8(l.name)), box);
    m_fields.push_back(box);
  }
  top->addLayout(form);
  auto* buttons = new QDialogButtonBox(
      QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
  connect(buttons, &QDialogButtonBox::accepted, this, [this] {
    save();
    accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this,
          &LimitsDialog::restoreDefaults);
  top->addWidget(buttons);
}

QDoubleSpinBox* LimitsDialog::field(const QString& name) const {
  for (QDoubleSpinBox* b : m_fields)
    if (b->objectName() == name) return b;
  return nullptr;
}

void LimitsDialog::save() const {
  QSettings s;
  const std::vector<sim::LimitInfo>& table = sim::limitTable();
  for (size_t i = 0; i < table.size(); ++i) {
    const auto v = static_cast<qulonglong>(m_fields[i]->value());
    if (v == defaultValue(table[i]))
      s.remove(key(table[i]));
    else
      s.setValue(key(table[i]), v);
  }
}

void LimitsDialog::restoreDefaults() {
  const std::vector<sim::LimitInfo>& table = sim::limitTable();
  for (size_t i = 0; i < table.size(); ++i)
    m_fields[i]->setValue(static_cast<double>(defaultValue(table[i])));
}

}  // namespace acumen::ide
