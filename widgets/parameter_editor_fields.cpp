// SPDX-License-Identifier: GPL-3.0-or-later
// The parameter editor's form: one field per parameter of the core's table, grouped in tabs and boxes, with
// its label, unit, range hint and tooltip; reading the fields back as JSON; what applies; each problem shown
// at its field; and the fields as tests and scripts reach them (setField, fieldText, ...).
#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "parameter_editor.hpp"

namespace recolab::widgets {

namespace {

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

// Suggestions for the text fields whose values come from elsewhere (the arena's goals, the shipped arenas);
// a Choice field's are the table's.
std::vector<std::string> choicesFor(const evolution::Parameter& p, const Json& base) {
  if (p.pointer == "/goal") {
    std::vector<std::string> goals{""};
    if (base.contains("arena") && base["arena"].is_object() && base["arena"].contains("goals"))
      for (const Json& g : base["arena"]["goals"])
        if (g.contains("name") && g["name"].is_string()) goals.push_back(g["name"].get<std::string>());
    return goals;
  }
  if (p.pointer == "/arenaFile") return {"open", "thesis-obstacles", "maze"};
  return p.choices;
}

QString rangeHint(const evolution::Parameter& p) {
  QStringList parts;
  if (p.range) parts << QString::fromStdString(p.rangeText());
  if (!p.rule.empty()) parts << QString::fromStdString(p.rule);
  return parts.join(QStringLiteral("; "));
}

// The field's tooltip: what it means, its unit, range and default, when it applies, and its JSON pointer.
QString toolTipFor(const evolution::Parameter& p, const std::string& whyNot) {
  QStringList lines;
  lines << QString::fromStdString(p.label) << QString::fromStdString(p.meaning);
  if (!p.unit.empty()) lines << QObject::tr("Unit: %1").arg(QString::fromStdString(p.unit));
  if (const QString range = rangeHint(p); !range.isEmpty()) lines << QObject::tr("Range: %1").arg(range);
  if (!p.choices.empty()) {
    QStringList choices;
    for (const auto& c : p.choices) choices << QString::fromStdString(c);
    lines << QObject::tr("Choices: %1").arg(choices.join(QStringLiteral(", ")));
  }
  const QString def = textOf(p.defaultValue());
  lines << QObject::tr("Default: %1").arg(def.isEmpty() ? QObject::tr("(empty)") : def);
  if (!p.applies.empty()) lines << QObject::tr("Applies %1.").arg(QString::fromStdString(p.applies));
  lines << QObject::tr("Experiment file: %1").arg(QString::fromStdString(p.pointer));
  if (!whyNot.empty()) lines << QObject::tr("Not used now: %1.").arg(QString::fromStdString(whyNot));
  return lines.join(QLatin1Char('\n'));
}

constexpr int kIntLimit = 1'000'000'000;  // spin boxes accept anything plausible; the core validates

}  // namespace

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
    for (const std::string& c : choicesFor(*f.parameter, base_)) box->addItem(QString::fromStdString(c));
    box->setCurrentText(text);
    building_ = false;
  }
  validate();
  updateModified();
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
  for (const evolution::ParameterGroup& g : evolution::parameterGroups()) {
    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    auto* page = new QWidget;
    auto* form = new QFormLayout(page);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    scroll->setWidget(page);
    const std::string key(g.key);
    const int tab = tabs_->addTab(scroll, tr(std::string(g.title).c_str()));
    groupTab_[key] = tab;
    // The group's fields in the table's order; a nested section (constraints, mutation, servo, ...) in its
    // own box.
    QFormLayout* target = form;
    std::string section;
    for (const evolution::Parameter& p : evolution::experimentParameters()) {
      const auto ptr = Json::json_pointer(p.pointer);
      if (p.group != key || p.kind == evolution::ParameterKind::Object || !base_.contains(ptr)) continue;
      const std::string parent = p.pointer.substr(0, p.pointer.rfind('/'));
      const std::string own = key == "general" ? "" : "/" + key;
      if (parent != own && parent != section) {
        auto* box = new QGroupBox(humanise(parent.substr(parent.rfind('/') + 1)));
        target = new QFormLayout(box);
        target->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
        form->addRow(box);
        section = parent;
      } else if (parent == own) {
        target = form;
        section.clear();
      }
      addField(p, base_.at(ptr), target, tab);
    }
  }
  building_ = false;
}

void ParameterEditor::addField(const evolution::Parameter& p, const Json& value, QFormLayout* form, int tab) {
  QString text = tr(p.label.c_str());
  if (!p.unit.empty()) text += QStringLiteral(" [%1]").arg(tr(p.unit.c_str()));
  auto* label = new QLabel(text);
  QWidget* editor = makeEditor(p, value);
  editor->setToolTip(toolTipFor(p, {}));
  label->setToolTip(editor->toolTip());
  auto* error = new QLabel;
  error->setStyleSheet(QStringLiteral("color: #c82828"));
  error->setWordWrap(true);
  error->hide();
  auto* cell = new QWidget;
  auto* v = new QVBoxLayout(cell);
  v->setContentsMargins(0, 0, 0, 0);
  auto* row = new QHBoxLayout;
  row->addWidget(editor, 1);
  if (const QString hint = rangeHint(p); !hint.isEmpty()) {
    auto* h = new QLabel(hint);
    h->setStyleSheet(QStringLiteral("color: gray"));
    row->addWidget(h);
  }
  v->addLayout(row);
  v->addWidget(error);
  form->addRow(label, cell);
  fields_.push_back(Field{&p, p.pointer, value, editor, label, error, tab});
}

QWidget* ParameterEditor::makeEditor(const evolution::Parameter& p, const Json& value) {
  if (value.is_boolean()) {
    auto* box = new QCheckBox;
    box->setChecked(value.get<bool>());
    connect(box, &QCheckBox::toggled, this, &ParameterEditor::edited);
    return box;
  }
  if (value.is_number_integer() && p.pointer != "/seed") {  // seeds are 64-bit: typed as text
    auto* box = new QSpinBox;
    box->setRange(-kIntLimit, kIntLimit);
    box->setValue(static_cast<int>(value.get<long long>()));
    box->setKeyboardTracking(false);
    connect(box, &QSpinBox::valueChanged, this, &ParameterEditor::edited);
    return box;
  }
  const std::vector<std::string> choices = choicesFor(p, base_);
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

void ParameterEditor::updateApplicability(const evolution::Experiment& e) {
  for (const Field& f : fields_) {
    const std::string why = f.parameter->whyInapplicable(e);
    const bool applies = why.empty();
    if (f.editor->isEnabled() != applies) {
      f.editor->setEnabled(applies);
      f.label->setEnabled(applies);
    }
    f.editor->setToolTip(toolTipFor(*f.parameter, why));
    f.label->setToolTip(f.editor->toolTip());
  }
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
    problems_ << (pointer.empty() ? message
                                  : QStringLiteral("%1: %2").arg(QString::fromStdString(pointer), message));
    return;
  }
  if (!best->error->text().isEmpty()) return;  // one message per field: the first
  best->error->setText(message);
  best->error->show();
  tabs_->setTabText(best->tab, tabs_->tabText(best->tab).remove(QStringLiteral(" ⚠")) + QStringLiteral(" ⚠"));
  problems_ << QStringLiteral("%1: %2").arg(tr(best->parameter->label.c_str()), message);
}

void ParameterEditor::clearErrors() {
  for (const Field& f : fields_) {
    f.error->clear();
    f.error->hide();
  }
  for (int i = 0; i < tabs_->count(); ++i)
    tabs_->setTabText(i, tabs_->tabText(i).remove(QStringLiteral(" ⚠")));
  problems_.clear();
  banner_->clear();
  banner_->hide();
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

QWidget* ParameterEditor::fieldEditor(const QString& pointer) const {
  for (const Field& f : fields_)
    if (QString::fromStdString(f.pointer) == pointer) return f.editor;
  return nullptr;
}

QString ParameterEditor::fieldError(const QString& pointer) const {
  for (const Field& f : fields_)
    if (QString::fromStdString(f.pointer) == pointer) return f.error->text();
  return {};
}

QStringList ParameterEditor::fieldPointers() const {
  QStringList out;
  for (const Field& f : fields_) out << QString::fromStdString(f.pointer);
  return out;
}

QStringList ParameterEditor::groupTitles() const {
  QStringList out;
  for (int i = 0; i < tabs_->count(); ++i) out << tabs_->tabText(i).remove(QStringLiteral(" ⚠"));
  return out;
}

void ParameterEditor::showGroup(const QString& group) {
  const auto it = groupTab_.find(group.toStdString());
  if (it != groupTab_.end()) tabs_->setCurrentIndex(it->second);
}

}  // namespace recolab::widgets
