// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parameter editor: every experiment parameter, grouped (general, EA, body, brain, simulation, fitness,
// learning), with units and ranges. The form is generated from the experiment's JSON, so a parameter added
// to the core appears here without touching this file; validation is the core's own (experimentFromJson,
// then validateExperiment), and each error is shown next to the field its JSON pointer names.

#include <QWidget>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "recolab/evolution/experiment.hpp"

class QComboBox;
class QFormLayout;
class QLabel;
class QTabWidget;

namespace recolab::widgets {

class ParameterEditor : public QWidget {
  Q_OBJECT
 public:
  explicit ParameterEditor(QWidget* parent = nullptr);

  /// Shows `experiment` (rebuilds the form). `baseDir` resolves relative robot/arena paths.
  void setExperiment(const evolution::Experiment& experiment, const std::filesystem::path& baseDir = {});
  /// Replaces the inline arena (from the arena editor); revalidates.
  void setArena(const arena::Arena& arena);
  /// Loads a shipped preset into the form.
  bool loadPreset(const QString& name);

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
  /// The message not tied to a field (e.g. a file problem), or "".
  QString generalError() const;
  /// Pointers of all fields in the form.
  QStringList fieldPointers() const;
  /// Selects the tab of a group ("ea", "body", "brain", "sim", "fitness", "learning", "general").
  void showGroup(const QString& group);

 signals:
  /// After every edit, with the validation outcome.
  void validityChanged(bool valid);
  void experimentChanged();
  /// The form became modified, or unmodified (edited back, shown anew or saved).
  void modifiedChanged(bool modified);
  /// The experiment was saved to `file` (from the form's own button or saveTo).
  void saved(const QString& file);

 private:
  struct Field {
    std::string pointer;
    Json original;  // type template for reading the widget back
    QWidget* editor = nullptr;
    QLabel* error = nullptr;
    int tab = 0;
  };
  void rebuild();
  void addFields(const Json& object, const std::string& pointer, QFormLayout* form, int tab);
  QWidget* makeEditor(const std::string& pointer, const Json& value);
  std::optional<Json> readField(const Field& field, QString* problem) const;
  void showError(const std::string& pointer, const QString& message);
  void clearErrors();
  void edited();
  void updateModified();

  Json base_;   // the experiment JSON the form started from (keeps fields the form does not show)
  Json saved_;  // json() when last shown or saved: the form is modified while json() differs
  bool modified_ = false;
  std::filesystem::path baseDir_;
  std::vector<Field> fields_;
  std::optional<evolution::Experiment> valid_;
  bool building_ = false;

  QComboBox* presets_ = nullptr;
  QLabel* banner_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  std::map<std::string, int> groupTab_;
};

}  // namespace recolab::widgets
