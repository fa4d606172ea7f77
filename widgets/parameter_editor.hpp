// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parameter editor: every experiment parameter, grouped as the experiment reads (the experiment itself,
// evolution, body, brain, fitness, learning, simulation), each with its label, unit, range, meaning and
// default from the core's parameter table (recolab/evolution/parameters.hpp); fields that do not apply to
// the experiment as edited are disabled, saying why. Validation is the core's (experimentProblems): every
// problem is marked at its field and listed at once. The preset box shows what is loaded; the cost of the
// run (evaluations, simulated time, wall time at this computer's measured speed) is shown before it starts.

#include <QWidget>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "recolab/evolution/experiment.hpp"
#include "recolab/evolution/parameters.hpp"

class QComboBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QTabWidget;

namespace recolab::widgets {

class ParameterEditor : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterEditor(QWidget* parent = nullptr);

  /// Shows `experiment` (rebuilds the form). `baseDir` resolves relative robot/arena paths. `source` is what
  /// the preset box shows: a preset's name, a file's name; empty: "custom".
  void setExperiment(const evolution::Experiment& experiment, const std::filesystem::path& baseDir = {},
                     const QString& source = {});
  /// Replaces the inline arena (from the arena editor); revalidates.
  void setArena(const arena::Arena& arena);
  /// Loads a shipped preset into the form (without asking: callers ask first).
  bool loadPreset(const QString& name);
  /// Asked before the form's own preset box or "Load preset" replaces a modified form: true lets it go on
  /// (saved or discarded). Without one the editor asks Save / Discard / Cancel itself.
  void setReplaceConfirmation(std::function<bool()> confirm) { confirmReplace_ = std::move(confirm); }

  /// The edited experiment if it is valid, else nullopt (messages are on screen).
  std::optional<evolution::Experiment> experiment() const { return valid_; }
  bool isValid() const { return valid_.has_value(); }
  /// The form as experiment JSON (whether or not it is valid).
  Json json() const;
  /// Re-runs validation; true if valid.
  bool validate();
  /// Saves the experiment file; refuses (false) while the form is invalid. A saved form is unmodified.
  bool saveTo(const std::filesystem::path& file);
  /// True when the form (with its arena) differs from the experiment last shown or saved.
  bool isModified() const { return modified_; }
  /// Takes the form as it is now as the saved state (not modified).
  void markSaved();

  /// Sets one field by JSON pointer ("/ea/mu") as if typed; false if there is no such field.
  bool setField(const QString& pointer, const QString& text);
  /// The error shown next to a field ("" when none).
  QString fieldError(const QString& pointer) const;
  /// The values a choice field offers (empty for other fields), and the text it shows.
  QStringList fieldChoices(const QString& pointer) const;
  QString fieldText(const QString& pointer) const;
  /// The field's editor (nullptr if there is none): enabled when the field applies, its tooltip.
  QWidget* fieldEditor(const QString& pointer) const;
  /// The banner: every problem, or a message not tied to a field (e.g. a file problem), or "".
  QString generalError() const;
  /// Every problem of the form, one line each ("Population μ: must be at least 1, got 0").
  QStringList problems() const { return problems_; }
  /// Pointers of all fields in the form.
  QStringList fieldPointers() const;
  /// The tab titles, in order.
  QStringList groupTitles() const;
  /// Selects the tab of a group ("general", "ea", "body", "brain", "fitness", "learning", "sim").
  void showGroup(const QString& group);
  /// What the preset box shows: the preset or file loaded, or "custom", and " (modified)" after edits.
  QString presetText() const;
  QPushButton* loadPresetButton() const { return load_; }

  /// The cost estimate line and the warning shown when the run takes hours ("" when there is none).
  QString costText() const;
  QString costWarning() const;
  /// The simulation speed the estimate uses (simulated seconds per wall second of one thread; 0 while it is
  /// measured) and the threads a run uses.
  double simulationSpeed() const { return speed_; }
  static int runThreads();

 signals:
  /// After every edit, with the validation outcome.
  void validityChanged(bool valid);
  void experimentChanged();
  /// The form became modified, or unmodified (edited back, shown anew or saved).
  void modifiedChanged(bool modified);
  /// The experiment was saved to `file` (from the form's own button or saveTo).
  void saved(const QString& file);
  /// The form's own preset box or button loaded the preset `name` (after asking about unsaved edits).
  void presetLoaded(const QString& name);
  /// The cost estimate changed (a new experiment, or the speed was measured).
  void costChanged();

 private:
  struct Field {
    const evolution::Parameter* parameter = nullptr;
    std::string pointer;
    Json original;  // type template for reading the widget back
    QWidget* editor = nullptr;
    QLabel* label = nullptr;
    QLabel* error = nullptr;
    int tab = 0;
  };
  void rebuild();
  void addField(const evolution::Parameter& p, const Json& value, QFormLayout* form, int tab);
  QWidget* makeEditor(const evolution::Parameter& p, const Json& value);
  std::optional<Json> readField(const Field& field, QString* problem) const;
  void showError(const std::string& pointer, const QString& message);
  void clearErrors();
  void edited();
  void updateModified();
  void updateApplicability(const evolution::Experiment& e);
  void updateCost(const std::optional<evolution::Experiment>& e);
  void refreshPresetBox();
  void choosePreset(const QString& name);
  bool confirmReplace();

  Json base_;   // the experiment JSON the form started from (keeps fields the form does not show)
  Json saved_;  // json() when last shown or saved: the form is modified while json() differs
  bool modified_ = false;
  std::filesystem::path baseDir_;
  std::vector<Field> fields_;
  std::optional<evolution::Experiment> valid_;
  QStringList problems_;
  bool building_ = false;
  QString source_;  // the preset or file shown, "" for custom
  bool sourceIsPreset_ = false;
  std::function<bool()> confirmReplace_;
  QString costKey_;  // the speed measurement the estimate waits for
  double speed_ = 0.0;
  std::optional<evolution::Experiment> costed_;

  QComboBox* presets_ = nullptr;
  QPushButton* load_ = nullptr;
  QLabel* cost_ = nullptr;
  QLabel* costWarning_ = nullptr;
  QLabel* banner_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  std::map<std::string, int> groupTab_;
};

}  // namespace recolab::widgets
