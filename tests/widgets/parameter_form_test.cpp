// SPDX-License-Identifier: GPL-3.0-or-later
// The parameter form reads like the experiment: its tabs in the experiment's order and its fields in the
// table's, fields that do not apply disabled (and enabled again as soon as they do), every problem listed at
// once, tooltips with the unit and the core's default, the preset box naming what is loaded, the cost of the
// run before it starts (with a warning when it takes hours), and the form's own Load preset and Continue
// asking before unsaved edits are replaced.

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>
#include <fstream>
#include <functional>

#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "recolab/evolution/experiment.hpp"
#include "run_controller.hpp"
#include "run_panel.hpp"

using recolab::widgets::MainWindow;
using recolab::widgets::ParameterEditor;

namespace {

constexpr int kPollMs = 20;
constexpr int kMeasureTimeoutMs = 60'000;

/// Presses `button` in the next message box (from inside its event loop); its text goes to `*text`.
void answer(QMessageBox::StandardButton button, QString* text = nullptr) {
  auto* poll = new QTimer;
  QObject::connect(poll, &QTimer::timeout, [poll, button, text] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    poll->stop();
    poll->deleteLater();
    if (text) *text = box->text();
    box->button(button)->click();
  });
  poll->start(kPollMs);
}

recolab::Json presetFile(const char* name) {
  std::ifstream in(std::string(RECOLAB_SOURCE_DIR) + "/presets/" + name + ".json");
  return recolab::Json::parse(in);
}

QStringList fieldsUnder(const ParameterEditor& editor, const QString& prefix) {
  QStringList out;
  for (const QString& p : editor.fieldPointers())
    if (p.startsWith(prefix)) out << p;
  return out;
}

class ParameterFormTest : public QObject {
  Q_OBJECT

 private slots:
  void tabsFollowTheExperimentAndFieldsTheirLogicalOrder() {
    ParameterEditor editor;
    QCOMPARE(editor.groupTitles(),
             (QStringList{"Experiment", "Evolution", "Body", "Brain", "Fitness", "Learning", "Simulation"}));
    // Population, children, strategy, generations: not alphabetical.
    QCOMPARE(fieldsUnder(editor, "/ea/"),
             (QStringList{"/ea/mu", "/ea/lambda", "/ea/strategy", "/ea/generations", "/ea/evolveBody",
                          "/ea/crossoverProbability"}));
    const QStringList learning = fieldsUnder(editor, "/learning/");
    QCOMPARE(learning.front(), QStringLiteral("/learning/enabled"));
  }

  void learningFieldsAreDisabledUntilLearningIsSwitchedOn() {
    ParameterEditor editor;
    QWidget* alpha = editor.fieldEditor("/learning/alpha");
    QVERIFY(alpha);
    QVERIFY(!alpha->isEnabled());
    QVERIFY2(alpha->toolTip().contains("lifetime learning"), qPrintable(alpha->toolTip()));
    QVERIFY(editor.setField("/learning/enabled", "true"));
    QVERIFY(alpha->isEnabled());
    QVERIFY(!alpha->toolTip().contains("Not used now"));
    // The stochastic method's settings only with that method; the swept hinges' passes only when swept.
    QWidget* sigma = editor.fieldEditor("/learning/explorationSigma");
    QVERIFY(!sigma->isEnabled());
    editor.setField("/brain/kind", "ffn");
    editor.setField("/learning/method", "stochastic");
    QVERIFY2(editor.isValid(), qPrintable(editor.generalError()));
    QVERIFY(sigma->isEnabled());
    QWidget* passes = editor.fieldEditor("/sim/jointIterations");
    QVERIFY(!passes->isEnabled());
    editor.setField("/sim/jointSolver", "sweeps");
    QVERIFY(passes->isEnabled());
    editor.setField("/learning/enabled", "false");
    QVERIFY(!alpha->isEnabled());
    QVERIFY(!sigma->isEnabled());
  }

  void everyProblemIsListedAtOnce() {
    ParameterEditor editor;
    editor.setField("/ea/mu", "0");
    editor.setField("/ea/crossoverProbability", "1.5");
    editor.setField("/sim/gravity", "-1");
    editor.setField("/fitness/trials", "0");
    QVERIFY(!editor.isValid());
    for (const char* p : {"/ea/mu", "/ea/crossoverProbability", "/sim/gravity", "/fitness/trials"})
      QVERIFY2(!editor.fieldError(p).isEmpty(), p);
    QCOMPARE(editor.problems().size(), 4);
    const QString banner = editor.generalError();
    for (const char* label : {"Population μ", "Crossover probability", "Gravity", "Trials TR"})
      QVERIFY2(banner.contains(QString::fromUtf8(label)), qPrintable(banner));
    QVERIFY(banner.contains("4 problems"));
  }

  void tooltipSaysMeaningUnitAndTheCoresDefault() {
    ParameterEditor editor;
    const recolab::Json defaults = recolab::evolution::toJson(recolab::evolution::Experiment{});
    const QString step = editor.fieldEditor("/sim/timeStep")->toolTip();
    QVERIFY2(step.contains("Unit: s"), qPrintable(step));
    QVERIFY2(step.contains("Default: " + QString::number(defaults["sim"]["timeStep"].get<double>())),
             qPrintable(step));
    QVERIFY(step.contains("physics step"));
    const QString mu = editor.fieldEditor("/ea/mu")->toolTip();
    QVERIFY2(mu.contains("Unit: robots"), qPrintable(mu));
    QVERIFY2(mu.contains("Default: " + QString::number(recolab::evolution::EaConfig{}.mu)), qPrintable(mu));
    QVERIFY(mu.contains("Range: ≥ 1"));
  }

  void presetBoxShowsWhatIsLoaded() {
    ParameterEditor editor;
    QCOMPARE(editor.presetText(), QStringLiteral("custom"));
    QVERIFY(editor.loadPreset("ch4"));
    QCOMPARE(editor.presetText(), QStringLiteral("ch4"));
    editor.setField("/ea/mu", "7");
    QCOMPARE(editor.presetText(), QStringLiteral("ch4 (modified)"));
    editor.setField("/ea/mu", QString::number(presetFile("ch4")["ea"]["mu"].get<int>()));
    QCOMPARE(editor.presetText(), QStringLiteral("ch4"));  // edited back

    // An experiment file opened in the workbench: its name.
    QTemporaryDir dir;
    const QString file = dir.filePath("walker.json");
    recolab::evolution::saveExperiment(file.toStdString(), recolab::evolution::loadPreset("ch3"));
    MainWindow window;
    window.setErrorReporter([](const QString&, const QString& text) { QFAIL(qPrintable(text)); });
    QVERIFY(window.openFile(file));
    QCOMPARE(window.parameterEditor()->presetText(), QStringLiteral("walker.json"));
    window.parameterEditor()->setField("/ea/generations", "3");
    QCOMPARE(window.parameterEditor()->presetText(), QStringLiteral("walker.json (modified)"));
  }

  void costIsEvaluationsTimesSecondsAndWarnsWhenLearningMakesItHours() {
    ParameterEditor editor;
    QVERIFY(editor.loadPreset("ch3"));
    const recolab::Json raw = presetFile("ch3");
    const long long robots = raw["ea"]["mu"].get<long long>() +
                             raw["ea"]["lambda"].get<long long>() * raw["ea"]["generations"].get<long long>();
    const long long trials = raw["fitness"]["trials"].get<long long>();
    const double seconds = raw["sim"]["seconds"].get<double>();
    QVERIFY2(editor.costText().contains(QString::number(robots * trials) + " evaluations"),
             qPrintable(editor.costText()));
    QVERIFY2(editor.costText().contains(QString::number(robots * trials * seconds, 'f', 0) + " s simulated"),
             qPrintable(editor.costText()));
    QTRY_VERIFY_WITH_TIMEOUT(editor.simulationSpeed() > 0.0, kMeasureTimeoutMs);
    QVERIFY2(editor.costText().contains(QString::number(ParameterEditor::runThreads()) + " threads"),
             qPrintable(editor.costText()));
    const double wall =
        robots * trials * seconds / (editor.simulationSpeed() * ParameterEditor::runThreads());
    QCOMPARE(editor.costWarning().isEmpty(), wall < 3600.0);

    // Learning: every robot runs its episodes too (and its trials before and after learning).
    editor.setField("/learning/enabled", "true");
    const recolab::learning::LearningConfig learning;
    const double learned = robots * (2.0 * trials * seconds + learning.episodes * learning.episodeSeconds);
    QVERIFY2(editor.costText().contains(QString::number(learned, 'f', 0) + " s simulated"),
             qPrintable(editor.costText()));
    QTRY_VERIFY_WITH_TIMEOUT(editor.simulationSpeed() > 0.0, kMeasureTimeoutMs);
    QVERIFY(learned / (editor.simulationSpeed() * ParameterEditor::runThreads()) >= 3600.0);
    QVERIFY2(editor.costWarning().contains("Lifetime learning"), qPrintable(editor.costWarning()));
    QVERIFY(editor.findChild<QLabel*>("costWarning")->isVisibleTo(&editor));
  }

  void editsNeverMoveTheFieldsUnderTheMouse() {
    // Shown at a realistic size: switching learning on adds a line to the cost and its warning appears, and
    // a bad value lists a problem; the fields' tabs stay where they were (a second click lands on the same
    // field).
    ParameterEditor editor;
    editor.resize(1200, 700);
    editor.show();
    QVERIFY(QTest::qWaitForWindowExposed(&editor));
    QVERIFY(editor.loadPreset("ch4"));
    auto* tabs = editor.findChild<QTabWidget*>();
    QVERIFY(tabs);
    QTRY_VERIFY_WITH_TIMEOUT(editor.simulationSpeed() > 0.0, kMeasureTimeoutMs);
    QApplication::processEvents();
    const QPoint before = tabs->mapTo(&editor, QPoint(0, 0));
    QVERIFY(editor.costWarning().isEmpty());
    editor.setField("/learning/enabled", "true");
    QTRY_VERIFY_WITH_TIMEOUT(!editor.costWarning().isEmpty(), kMeasureTimeoutMs);
    QApplication::processEvents();
    QCOMPARE(tabs->mapTo(&editor, QPoint(0, 0)), before);
    editor.setField("/ea/mu", "0");
    QVERIFY(!editor.fieldError("/ea/mu").isEmpty());
    QApplication::processEvents();
    QCOMPARE(tabs->mapTo(&editor, QPoint(0, 0)), before);
  }

  void loadPresetWithUnsavedEditsAsksAndCancelKeepsThem() {
    MainWindow window;
    window.newFromPreset("default");
    ParameterEditor* editor = window.parameterEditor();
    editor->setField("/ea/mu", "7");
    QVERIFY(editor->isModified());

    // Another preset chosen in the box: asked, Cancel keeps the edit and the box.
    auto* box = editor->findChild<QComboBox*>("presetBox");
    const int ch4 = box->findData(QStringLiteral("ch4"));
    QVERIFY(ch4 >= 0);
    QString question;
    answer(QMessageBox::Cancel, &question);
    box->setCurrentIndex(ch4);
    emit box->activated(ch4);
    QVERIFY2(question.contains("unsaved"), qPrintable(question));
    QCOMPARE(editor->fieldText("/ea/mu"), QStringLiteral("7"));
    QCOMPARE(editor->presetText(), QStringLiteral("default (modified)"));

    // Load preset (the one loaded): asked again; Discard loads it.
    question.clear();
    answer(QMessageBox::Discard, &question);
    editor->loadPresetButton()->click();
    QVERIFY(!question.isEmpty());
    QCOMPARE(editor->fieldText("/ea/mu"), QString::number(recolab::evolution::loadPreset("default").ea.mu));
    QCOMPARE(editor->presetText(), QStringLiteral("default"));
    QVERIFY(!editor->isModified());
  }

  void continueWithUnsavedEditsAsksFirst() {
    MainWindow window;
    window.setErrorReporter([](const QString&, const QString&) {});
    window.newFromPreset("default");
    ParameterEditor* editor = window.parameterEditor();
    QTemporaryDir dir;
    const QString db = dir.filePath("missing.db");
    window.runPanel()->setStoredRun(db, 1, 5, QStringLiteral("stopped"));
    editor->setField("/ea/mu", "7");
    const QString before = window.runPanel()->statusText();
    QString question;
    answer(QMessageBox::Cancel, &question);
    window.runPanel()->continueButton()->click();
    QVERIFY2(question.contains("unsaved"), qPrintable(question));
    QCOMPARE(window.runPanel()->statusText(), before);  // nothing was attempted
    QCOMPARE(editor->fieldText("/ea/mu"), QStringLiteral("7"));
    // Discard: the run is continued (here it cannot be: the database does not exist).
    answer(QMessageBox::Discard);
    window.runPanel()->continueButton()->click();
    QTRY_VERIFY(window.runPanel()->statusText() != before);
  }
};

}  // namespace

QTEST_MAIN(ParameterFormTest)
#include "parameter_form_test.moc"
