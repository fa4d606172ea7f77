// SPDX-License-Identifier: GPL-3.0-or-later
#include "parameter_editor.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "dialogs.hpp"
#include "recolab/fitness/fitness.hpp"
#include "recolab/learning/learning.hpp"

namespace recolab::widgets {

namespace {

// How a parameter is presented: label, unit and the range the core accepts (shown as a hint; the core's
// validation is what decides). Pointers not listed get a label made from their key.
struct Annotation {
  const char* pointer;
  const char* label;
  const char* unit;
  const char* range;
};
constexpr Annotation kAnnotations[] = {
    {"/name", "Experiment name", "", ""},
    {"/seed", "Run seed", "", "≥ 0; same seed, same run"},
    {"/arenaFile", "Arena name", "", "shipped name or file"},
    {"/goal", "Goal", "", "goal name or X,Y (m); empty for distance fitness"},
    {"/seedRobots", "Seed robots", "", "robot files, comma-separated"},
    {"/ea/mu", "Population μ", "robots", "≥ 1"},
    {"/ea/lambda", "Children λ", "robots", "≥ 1 (≥ μ for comma)"},
    {"/ea/strategy", "Strategy", "", "plus = (μ+λ), comma = (μ,λ)"},
    {"/ea/generations", "Generations", "", "≥ 0"},
    {"/ea/crossoverProbability", "Crossover probability", "", "[0, 1]"},
    {"/ea/evolveBody", "Evolve bodies", "", "off: brains only"},
    {"/body/minParts", "Initial parts, min", "parts", "≥ 0, besides the core (RoboGen's numInitialParts)"},
    {"/body/maxParts", "Initial parts, max", "parts", "≥ min"},
    {"/body/initialPartsIncludeCore", "Initial parts count the core", "",
     "on: ReCoLab 0.2 and earlier; off: RoboGen"},
    {"/body/constraints/maxSensors", "Max sensors", "", "Arduino Leonardo: 3"},
    {"/body/constraints/maxMotors", "Max motors", "", "Arduino Leonardo: 8"},
    {"/body/constraints/maxParts", "Max parts", "parts", "0 = no limit"},
    {"/body/constraints/checkOverlap", "Reject self-intersecting bodies", "", ""},
    {"/body/mutation/nodeInsertion", "Node insertion", "probability", "[0, 1]"},
    {"/body/mutation/subtreeRemoval", "Subtree removal", "probability", "[0, 1]"},
    {"/body/mutation/subtreeDuplication", "Subtree duplication", "probability", "[0, 1]"},
    {"/body/mutation/subtreeSwap", "Subtree swap", "probability", "[0, 1]"},
    {"/body/mutation/nodeRemoval", "Node removal", "probability", "[0, 1]"},
    {"/body/mutation/parameterModification", "Parameter modification", "probability", "[0, 1]"},
    {"/body/mutation/parameterSigma", "Parameter σ", "normalised", "> 0"},
    {"/body/mutation/maxAttempts", "Attempts per operator", "", "≥ 1"},
    {"/brain/kind", "Network", "", "recurrent (RoboGen) or ffn (ReCoAl)"},
    {"/brain/mutation/probability", "Mutation probability", "per parameter", "[0, 1]"},
    {"/brain/mutation/sigma", "Mutation σ", "", "> 0"},
    {"/brain/mutation/bound", "Weight/bias bound", "±", "> 0"},
    {"/brain/mutation/addHidden", "Add hidden neuron", "probability", "[0, 1]"},
    {"/brain/mutation/removeHidden", "Remove hidden neuron", "probability", "[0, 1]"},
    {"/brain/mutation/maxHidden", "Max hidden neurons", "", "≥ 0"},
    {"/brain/mutation/oscillatorProbability", "New neuron is oscillator", "probability", "[0, 1]"},
    {"/sim/engine", "Physics engine", "", "robot (ReCoLab's) or bullet (the reference)"},
    {"/sim/timeStep", "Physics step", "s", "> 0"},
    {"/sim/actuationHz", "Actuation rate", "Hz", "> 0"},
    {"/sim/seconds", "Evaluation length", "s", "> 0"},
    {"/sim/gravity", "Gravity", "m/s²", ""},
    {"/sim/solverIterations", "Solver iterations", "", "≥ 1"},
    {"/sim/jointIterations", "Hinge passes per iteration (swept hinges)", "", "1-100"},
    {"/sim/jointSolver", "Hinge and contact solver (robot engine)", "",
     "articulated (ODE's exact step, revision 6), direct (revision 5) or sweeps (revision 4)"},
    {"/sim/acosTurnRate", "Gyroscope as revision 4 (acos)", "", "false (atan2) or true"},
    {"/sim/selfCollision", "Parts collide with each other", "", "true (RoboGen) or false"},
    {"/sim/contactPoints", "Contact points (robot engine)", "",
     "fresh (ODE's, RoboGen's) or persistent (revision 4)"},
    {"/sim/bulletContacts", "Contact model (bullet engine)", "",
     "robogen (RoboGen's soft contacts) or bullet (Bullet's own, revision 6)"},
    {"/sim/holdSteps", "Hold steps before the brain acts", "", "0-1000"},
    {"/sim/startHeight", "Start height", "m", "≥ 0"},
    {"/sim/maxLinearVelocity", "Divergence: max speed", "m/s", "> 0"},
    {"/sim/maxAngularVelocity", "Divergence: max angular speed", "rad/s", "> 0"},
    {"/sim/maxSeparation", "Divergence: max joint separation", "m", "> 0"},
    {"/sim/servo/maxVelocity", "Servo max velocity", "rad/s", "> 0"},
    {"/sim/servo/maxTorque", "Servo max torque", "N·m", "> 0"},
    {"/sim/servo/proportionalGain", "Servo gain", "", "> 0"},
    {"/sim/servo/rangeDeg", "Servo range", "°", "output [0,1] → ±range"},
    {"/sim/noise/sensorSigma", "Sensor noise σ", "sensor units", "≥ 0"},
    {"/sim/noise/motorFraction", "Motor noise", "fraction of signal", "≥ 0"},
    {"/fitness/name", "Fitness function", "", ""},
    {"/fitness/trials", "Trials TR", "", "≥ 1; the best counts"},
    {"/fitness/cellSize", "A* cell", "m", "> 0"},
    {"/fitness/maxParts", "A*: max parts", "parts", "more score 0"},
    {"/fitness/stationarySpeed", "Stationary below", "m/s", "≥ 0"},
    {"/fitness/trackingWeight", "Path-tracking weight", "", "> 0"},
    {"/fitness/replanInterval", "Replan interval", "s", "> 0"},
    {"/fitness/finalDistance", "A*: final distance d_f", "", "straight (Eq. 4.5) or route (along A*)"},
    {"/fitness/objectives", "NSGA-II objectives", "", "term names, comma-separated"},
    {"/fitness/base", "NSGA-II reported fitness", "", ""},
    {"/fitness/stopAtGoal", "Goal: stop on arrival", "", "on: 10 and stop; off: score the end"},
    {"/learning/enabled", "Lifetime learning (ReCoAl)", "", "off = standard EA"},
    {"/learning/episodes", "Episodes EP", "", "≥ 1"},
    {"/learning/episodeSeconds", "Episode length", "s", "> 0"},
    {"/learning/alpha", "Learning rate α", "", "> 0"},
    {"/learning/beta", "Trace discount β", "", "[0, 1)"},
    {"/learning/reward", "Reward", "", "Eq. 5.23 / 5.24 / 5.25"},
    {"/learning/writeBack", "Lamarckian write-back", "", "off = Baldwinian"},
    {"/learning/recordMotorSteps", "Motor steps recorded", "steps", "≥ 0"},
    {"/learning/method", "Learning method", "", "thesis (Alg. 4) / stochastic (ffn only)"},
    {"/learning/explorationSigma", "Exploration σ", "output range", "(0, 1]; stochastic only"},
    {"/learning/baselineSteps", "Reward baseline τ", "steps", "≥ 1; stochastic only"},
};

const Annotation* annotation(const std::string& pointer) {
  for (const Annotation& a : kAnnotations)
    if (pointer == a.pointer) return &a;
  return nullptr;
}

// Groups, in tab order: top-level key → tab title. Scalars at the top level go to "general".
const std::pair<const char*, const char*> kGroups[] = {
    {"general", "General"}, {"ea", "Evolution (EA)"}, {"body", "Body"},         {"brain", "Brain"},
    {"sim", "Simulation"},  {"fitness", "Fitness"},   {"learning", "Learning"},
};
// Top-level keys the form does not show: file format markers, and the arena (edited in the arena editor).
const char* const kHidden[] = {"format", "version", "arena"};

QString humanise(const std::string& key) {
  QString out;
  for (const QChar c : QString::fromStdString(key)) {
    if (c.isUpper() && !out.isEmpty()) out += QLatin1Char(' ');
    out += out.isEmpty() ? c.toUpper() : c.toLower();
  }
  return out;
}

QString textOf(const Json& v) {
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  if (v.is_number_float()) return QString::number(v.get<double>(), 'g', 12);
  if (v.is_array()) {
    QStringList parts;
    for (const Json& e : v) parts << textOf(e);
    return parts.join(QStringLiteral(", "));
  }
  return QString::fromStdString(v.dump());
}

std::vector<std::string> choicesFor(const std::string& pointer, const Json& base) {
  if (pointer == "/fitness/name" || pointer == "/fitness/base") return fitness::fitnessNames();
  if (pointer == "/learning/reward") return learning::rewardNames();
  if (pointer == "/learning/method") return learning::learningMethodNames();
  if (pointer == "/brain/kind") return {"recurrent", "ffn"};
  if (pointer == "/ea/strategy") return {"plus", "comma"};
  if (pointer == "/sim/engine") return {"robot", "bullet"};
  if (pointer == "/sim/jointSolver") return {"articulated", "direct", "sweeps"};
  if (pointer == "/sim/contactPoints") return {"fresh", "persistent"};
  if (pointer == "/sim/bulletContacts") return {"robogen", "bullet"};
  if (pointer == "/fitness/finalDistance")
    return {fitness::kFinalDistanceStraight, fitness::kFinalDistanceRoute};
  if (pointer == "/goal") {
    std::vector<std::string> goals{""};
    if (base.contains("arena") && base["arena"].is_object() && base["arena"].contains("goals"))
      for (const Json& g : base["arena"]["goals"])
        if (g.contains("name") && g["name"].is_string()) goals.push_back(g["name"].get<std::string>());
    return goals;
  }
  if (pointer == "/arenaFile") return {"open", "thesis-obstacles", "maze"};
  return {};
}

constexpr int kIntLimit = 1'000'000'000;  // spin boxes accept anything plausible; the core validates

}  // namespace

ParameterEditor::ParameterEditor(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Preset:")));
  presets_ = new QComboBox;
  for (const std::string& name : evolution::presetNames()) presets_->addItem(QString::fromStdString(name));
  top->addWidget(presets_);
  auto* load = new QPushButton(tr("Load preset"));
  connect(load, &QPushButton::clicked, this, [this] { loadPreset(presets_->currentText()); });
  top->addWidget(load);
  top->addStretch();
  auto* save = new QPushButton(tr("Save experiment…"));
  connect(save, &QPushButton::clicked, this, [this] {
    const QString f =
        askSaveFileName(this, tr("Save experiment"), {}, tr("Experiment (*.json)"), QStringLiteral(".json"));
    if (!f.isEmpty()) saveTo(f.toStdString());
  });
  connect(this, &ParameterEditor::validityChanged, save, &QPushButton::setEnabled);
  top->addWidget(save);
  layout->addLayout(top);
  banner_ = new QLabel;
  banner_->setWordWrap(true);
  banner_->setStyleSheet(QStringLiteral("color: #c82828; font-weight: bold"));
  banner_->hide();
  layout->addWidget(banner_);
  tabs_ = new QTabWidget;
  layout->addWidget(tabs_, 1);
  setExperiment(evolution::Experiment{});
}

void ParameterEditor::setExperiment(const evolution::Experiment& experiment,
                                    const std::filesystem::path& baseDir) {
  base_ = evolution::toJson(experiment);
  baseDir_ = baseDir;
  rebuild();
  validate();
  markSaved();
}

void ParameterEditor::markSaved() {
  saved_ = json();
  updateModified();
}

void ParameterEditor::updateModified() {
  const bool modified = json() != saved_;
  if (modified == modified_) return;
  modified_ = modified;
  emit modifiedChanged(modified_);
}

void ParameterEditor::setArena(const arena::Arena& arena) {
  const Json current = json();
  base_ = current;
  base_["arena"] = arena::toJson(arena);
  // The goal choices depend on the arena: refresh them in place, keeping the typed text.
  for (Field& f : fields_) {
    if (f.pointer != "/goal") continue;
    auto* box = static_cast<QComboBox*>(f.editor);
    const QString text = box->currentText();
    building_ = true;
    box->clear();
    for (const std::string& c : choicesFor("/goal", base_)) box->addItem(QString::fromStdString(c));
    box->setCurrentText(text);
    building_ = false;
  }
  validate();
  updateModified();
}

bool ParameterEditor::loadPreset(const QString& name) {
  try {
    setExperiment(evolution::loadPreset(name.toStdString()));
    presets_->setCurrentText(name);
    return true;
  } catch (const Error& e) {
    banner_->setText(tr("Cannot load preset '%1': %2").arg(name, QString::fromStdString(e.what())));
    banner_->show();
    return false;
  }
}

void ParameterEditor::rebuild() {
  building_ = true;
  fields_.clear();
  groupTab_.clear();
  while (tabs_->count() > 0) {
    QWidget* page = tabs_->widget(0);
    tabs_->removeTab(0);
    delete page;
  }
  std::map<std::string, QFormLayout*> forms;
  for (const auto& [key, title] : kGroups) {
    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    auto* page = new QWidget;
    auto* form = new QFormLayout(page);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    scroll->setWidget(page);
    groupTab_[key] = tabs_->addTab(scroll, tr(title));
    forms[key] = form;
  }
  for (auto it = base_.begin(); it != base_.end(); ++it) {
    const std::string& key = it.key();
    if (std::find_if(std::begin(kHidden), std::end(kHidden), [&](const char* h) { return key == h; }) !=
        std::end(kHidden))
      continue;
    if (it->is_object()) {
      const std::string group = forms.count(key) ? key : "general";
      addFields(*it, "/" + key, forms[group], groupTab_[group]);
    } else {
      Json single = Json::object();
      single[key] = *it;
      addFields(single, "", forms["general"], groupTab_["general"]);
    }
  }
  building_ = false;
}

void ParameterEditor::addFields(const Json& object, const std::string& pointer, QFormLayout* form, int tab) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string p = pointer + "/" + it.key();
    if (it->is_object()) {
      // A nested group (servo, noise, mutation, …) in its own box.
      auto* box = new QGroupBox(humanise(it.key()));
      auto* sub = new QFormLayout(box);
      addFields(*it, p, sub, tab);
      form->addRow(box);
      continue;
    }
    const Annotation* a = annotation(p);
    QString label = a ? tr(a->label) : humanise(it.key());
    if (a && *a->unit) label += QStringLiteral(" [%1]").arg(tr(a->unit));
    QWidget* editor = makeEditor(p, *it);
    editor->setToolTip(QString::fromStdString(p) +
                       (a && *a->range ? QStringLiteral(": ") + tr(a->range) : QString()));
    auto* error = new QLabel;
    error->setStyleSheet(QStringLiteral("color: #c82828"));
    error->setWordWrap(true);
    error->hide();
    auto* cell = new QWidget;
    auto* v = new QVBoxLayout(cell);
    v->setContentsMargins(0, 0, 0, 0);
    auto* row = new QHBoxLayout;
    row->addWidget(editor, 1);
    if (a && *a->range) {
      auto* hint = new QLabel(tr(a->range));
      hint->setStyleSheet(QStringLiteral("color: gray"));
      row->addWidget(hint);
    }
    v->addLayout(row);
    v->addWidget(error);
    form->addRow(label, cell);
    fields_.push_back(Field{p, *it, editor, error, tab});
  }
}

QWidget* ParameterEditor::makeEditor(const std::string& pointer, const Json& value) {
  if (value.is_boolean()) {
    auto* box = new QCheckBox;
    box->setChecked(value.get<bool>());
    connect(box, &QCheckBox::toggled, this, &ParameterEditor::edited);
    return box;
  }
  if (value.is_number_integer() && pointer != "/seed") {  // seeds are 64-bit: typed as text
    auto* box = new QSpinBox;
    box->setRange(-kIntLimit, kIntLimit);
    box->setValue(static_cast<int>(value.get<long long>()));
    box->setKeyboardTracking(false);
    connect(box, &QSpinBox::valueChanged, this, &ParameterEditor::edited);
    return box;
  }
  const std::vector<std::string> choices = choicesFor(pointer, base_);
  if (!choices.empty() && value.is_string()) {
    auto* box = new QComboBox;
    box->setEditable(true);
    for (const std::string& c : choices) box->addItem(QString::fromStdString(c));
    box->setCurrentText(textOf(value));
    connect(box, &QComboBox::currentTextChanged, this, &ParameterEditor::edited);
    return box;
  }
  // Floats, strings and lists: typed text, parsed back by the field's type.
  auto* line = new QLineEdit(textOf(value));
  connect(line, &QLineEdit::editingFinished, this, &ParameterEditor::edited);
  return line;
}

std::optional<Json> ParameterEditor::readField(const Field& f, QString* problem) const {
  if (auto* box = qobject_cast<QCheckBox*>(f.editor)) return Json(box->isChecked());
  if (auto* box = qobject_cast<QSpinBox*>(f.editor)) return Json(box->value());
  const QString text = qobject_cast<QComboBox*>(f.editor) ? static_cast<QComboBox*>(f.editor)->currentText()
                                                          : static_cast<QLineEdit*>(f.editor)->text();
  if (f.original.is_number_integer()) {
    bool ok = false;
    const qulonglong v = text.trimmed().toULongLong(&ok);
    if (!ok) {
      *problem = tr("not a non-negative integer: \"%1\"").arg(text);
      return std::nullopt;
    }
    return Json(static_cast<std::uint64_t>(v));
  }
  if (f.original.is_number()) {
    bool ok = false;
    const double v = text.trimmed().toDouble(&ok);
    if (!ok || !std::isfinite(v)) {
      *problem = tr("not a number: \"%1\"").arg(text);
      return std::nullopt;
    }
    return Json(v);
  }
  if (f.original.is_array()) {
    Json list = Json::array();
    const bool numbers = !f.original.empty() && f.original.front().is_number();
    for (const QString& part : text.split(QLatin1Char(','), Qt::SkipEmptyParts)) {
      const QString item = part.trimmed();
      if (item.isEmpty()) continue;
      if (numbers) {
        bool ok = false;
        const double v = item.toDouble(&ok);
        if (!ok) {
          *problem = tr("not a number: \"%1\"").arg(item);
          return std::nullopt;
        }
        list.push_back(v);
      } else {
        list.push_back(item.toStdString());
      }
    }
    return list;
  }
  return Json(text.trimmed().toStdString());
}

Json ParameterEditor::json() const {
  Json j = base_;
  for (const Field& f : fields_) {
    QString problem;
    if (auto v = readField(f, &problem)) j[nlohmann::json::json_pointer(f.pointer)] = *v;
  }
  return j;
}

bool ParameterEditor::validate() {
  clearErrors();
  bool typed = true;
  Json j = base_;
  for (const Field& f : fields_) {
    QString problem;
    if (auto v = readField(f, &problem)) {
      j[nlohmann::json::json_pointer(f.pointer)] = *v;
    } else {
      showError(f.pointer, problem);
      typed = false;
    }
  }
  std::optional<evolution::Experiment> result;
  if (typed) {
    try {
      evolution::Experiment e = evolution::experimentFromJson(JsonCursor(j, "experiment"), baseDir_);
      evolution::validateExperiment(e);
      result = std::move(e);
    } catch (const FieldError& e) {
      showError(e.path(), QString::fromStdString(e.reason()));
    } catch (const Error& e) {
      banner_->setText(QString::fromStdString(e.what()));
      banner_->show();
    }
  }
  valid_ = std::move(result);
  emit validityChanged(valid_.has_value());
  return valid_.has_value();
}

void ParameterEditor::showError(const std::string& pointer, const QString& message) {
  // The field the pointer names, or the nearest enclosing one shown in the form.
  const Field* best = nullptr;
  for (const Field& f : fields_) {
    if (pointer == f.pointer || pointer.rfind(f.pointer + "/", 0) == 0) {
      if (!best || f.pointer.size() > best->pointer.size()) best = &f;
    }
  }
  if (!best) {
    banner_->setText(QStringLiteral("%1: %2").arg(QString::fromStdString(pointer), message));
    banner_->show();
    return;
  }
  best->error->setText(message);
  best->error->show();
  tabs_->setTabText(best->tab, tabs_->tabText(best->tab).remove(QStringLiteral(" ⚠")) + QStringLiteral(" ⚠"));
  banner_->setText(tr("Fix the marked field before saving or starting a run."));
  banner_->show();
}

void ParameterEditor::clearErrors() {
  for (const Field& f : fields_) {
    f.error->clear();
    f.error->hide();
  }
  for (int i = 0; i < tabs_->count(); ++i)
    tabs_->setTabText(i, tabs_->tabText(i).remove(QStringLiteral(" ⚠")));
  banner_->clear();
  banner_->hide();
}

void ParameterEditor::edited() {
  if (building_) return;
  validate();
  updateModified();
  emit experimentChanged();
}

bool ParameterEditor::saveTo(const std::filesystem::path& file) {
  if (!validate()) return false;
  try {
    evolution::saveExperiment(file, *valid_);
    markSaved();
    emit saved(QString::fromStdString(file.string()));
    return true;
  } catch (const Error& e) {
    banner_->setText(QString::fromStdString(e.what()));
    banner_->show();
    return false;
  }
}

bool ParameterEditor::setField(const QString& pointer, const QString& text) {
  for (const Field& f : fields_) {
    if (QString::fromStdString(f.pointer) != pointer) continue;
    if (auto* box = qobject_cast<QCheckBox*>(f.editor)) {
      box->setChecked(text == QLatin1String("true") || text == QLatin1String("1"));
    } else if (auto* box = qobject_cast<QSpinBox*>(f.editor)) {
      box->setValue(text.toInt());
    } else if (auto* box = qobject_cast<QComboBox*>(f.editor)) {
      box->setCurrentText(text);
    } else {
      auto* line = static_cast<QLineEdit*>(f.editor);
      line->setText(text);
      emit line->editingFinished();
    }
    return true;
  }
  return false;
}

QStringList ParameterEditor::fieldChoices(const QString& pointer) const {
  QStringList out;
  for (const Field& f : fields_) {
    if (QString::fromStdString(f.pointer) != pointer) continue;
    if (auto* box = qobject_cast<QComboBox*>(f.editor))
      for (int i = 0; i < box->count(); ++i) out << box->itemText(i);
  }
  return out;
}

QString ParameterEditor::fieldText(const QString& pointer) const {
  for (const Field& f : fields_) {
    if (QString::fromStdString(f.pointer) != pointer) continue;
    if (auto* box = qobject_cast<QCheckBox*>(f.editor)) return box->isChecked() ? "true" : "false";
    if (auto* box = qobject_cast<QSpinBox*>(f.editor)) return QString::number(box->value());
    if (auto* box = qobject_cast<QComboBox*>(f.editor)) return box->currentText();
    return static_cast<QLineEdit*>(f.editor)->text();
  }
  return {};
}

QString ParameterEditor::fieldError(const QString& pointer) const {
  for (const Field& f : fields_)
    if (QString::fromStdString(f.pointer) == pointer) return f.error->text();
  return {};
}

QString ParameterEditor::generalError() const {
  return banner_->text();
}

QStringList ParameterEditor::fieldPointers() const {
  QStringList out;
  for (const Field& f : fields_) out << QString::fromStdString(f.pointer);
  return out;
}

void ParameterEditor::showGroup(const QString& group) {
  const auto it = groupTab_.find(group.toStdString());
  if (it != groupTab_.end()) tabs_->setCurrentIndex(it->second);
}

}  // namespace recolab::widgets
