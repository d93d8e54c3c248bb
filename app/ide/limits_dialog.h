// Model > Limits... (issue 17, item 4): every limit of core/sim/limits.h (live objects,
// object-tree depth, discrete steps at one instant, continuous steps, largest vector, nesting
// depth of the source, symbolic expansion nodes), set for the runs and checks of this IDE and
// kept in QSettings ("limits/NAME", e.g. "limits/max-objects"). Each field shows the limit's
// neutral name, the one a run's error message names and `acumen-cli run --NAME` sets.
// EngineSession (runs), the live checker and the sweep dialog take the saved values through
// applyLimitSettings: they become run options of the one pipeline, nothing in core/ reads them.
#pragma once

#include <QDialog>
#include <QString>
#include <vector>

namespace acumen {
struct FrontEndOptions;
}
namespace acumen::sim {
struct RunLimits;
}

class QDoubleSpinBox;

namespace acumen::ide {

// The saved limits written into a run's options (core's defaults where none is saved).
void applyLimitSettings(FrontEndOptions& frontEnd, sim::RunLimits& run);

class LimitsDialog : public QDialog {
  Q_OBJECT
 public:
  explicit LimitsDialog(QWidget* parent = nullptr);

  // The field of the limit `name` ("max-objects"; the object name of its spin box too).
  QDoubleSpinBox* field(const QString& name) const;
  // Saves the fields in QSettings (a value equal to the default is removed).
  void save() const;
  void restoreDefaults();

 private:
  std::vector<QDoubleSpinBox*> m_fields;  // in the order of sim::limitTable()
};

}  // namespace acumen::ide
