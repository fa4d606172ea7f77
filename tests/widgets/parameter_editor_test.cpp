// SPDX-License-Identifier: GPL-3.0-or-later
// Parameter editor: every group is in the form; an invalid value shows the core's message next to its field
// and blocks both saving and launching; a valid form saves an experiment file that loads back equal.

#include "parameter_editor.hpp"

#include <QPushButton>
#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>

#include "recolab/evolution/experiment.hpp"
#include "run_controller.hpp"
#include "run_panel.hpp"

using recolab::widgets::ParameterEditor;

namespace {

class ParameterEditorTest : public QObject {
  Q_OBJECT

 private slots:
  void everyGroupHasItsParameters() {
    ParameterEditor editor;
    QVERIFY(editor.isValid());
    const QStringList fields = editor.fieldPointers();
    for (const char* p :
         {"/name", "/seed", "/ea/mu", "/ea/lambda", "/ea/strategy", "/ea/generations", "/body/minParts",
          "/body/mutation/nodeInsertion", "/body/constraints/maxMotors", "/brain/kind",
          "/brain/mutation/sigma", "/sim/timeStep", "/sim/seconds", "/sim/servo/maxTorque", "/fitness/name",
          "/fitness/trials", "/learning/enabled", "/learning/alpha", "/learning/beta"})
      QVERIFY2(fields.contains(QString::fromLatin1(p)), p);
    QVERIFY(!fields.contains(QStringLiteral("/arena/size")));  // the arena is the arena editor's
  }

  void physicsEngineIsAChoice() {
    ParameterEditor editor;
    QVERIFY(editor.fieldPointers().contains(QStringLiteral("/sim/engine")));
    QCOMPARE(editor.experiment()->sim.engine, recolab::sim::Engine::Recolab);  // the default
    QVERIFY(editor.setField(QStringLiteral("/sim/engine"), QStringLiteral("bullet")));
    QVERIFY(editor.isValid());
    QCOMPARE(editor.experiment()->sim.engine, recolab::sim::Engine::Bullet);
    editor.setField(QStringLiteral("/sim/engine"), QStringLiteral("ode"));
    QVERIFY(!editor.isValid());
    QVERIFY2(editor.fieldError(QStringLiteral("/sim/engine")).contains(QStringLiteral("bullet")),
             qPrintable(editor.fieldError(QStringLiteral("/sim/engine"))));
  }

  void hingeSolverOffersEveryRevisionsSolver() {
    // The choices are the ones the settings accept (revision 6's articulated solver among them, as the
    // default); each chosen value reaches the experiment.
    ParameterEditor editor;
    const QString field = QStringLiteral("/sim/jointSolver");
    QCOMPARE(editor.fieldChoices(field), (QStringList{QStringLiteral("articulated"), QStringLiteral("direct"),
                                                      QStringLiteral("sweeps")}));
    QCOMPARE(editor.fieldText(field), QStringLiteral("articulated"));
    QCOMPARE(editor.experiment()->sim.jointSolver, recolab::sim::JointSolver::Articulated);
    const std::pair<const char*, recolab::sim::JointSolver> expected[] = {
        {"direct", recolab::sim::JointSolver::Direct},
        {"sweeps", recolab::sim::JointSolver::Sweeps},
        {"articulated", recolab::sim::JointSolver::Articulated}};
    for (const auto& [name, solver] : expected) {
      QVERIFY(editor.setField(field, QString::fromLatin1(name)));
      QVERIFY2(editor.isValid(), qPrintable(editor.fieldError(field)));
      QCOMPARE(editor.experiment()->sim.jointSolver, solver);
    }
  }

  void invalidMuShowsMessageAndBlocksSaving() {
    ParameterEditor editor;
    QSignalSpy validity(&editor, &ParameterEditor::validityChanged);
    QVERIFY(editor.setField(QStringLiteral("/ea/mu"), QStringLiteral("0")));
    QVERIFY(!editor.isValid());
    QVERIFY(!validity.isEmpty());
    QCOMPARE(validity.last().at(0).toBool(), false);
    const QString message = editor.fieldError(QStringLiteral("/ea/mu"));
    QVERIFY2(message.contains(QStringLiteral("at least 1")), qPrintable(message));
    QVERIFY(editor.fieldError(QStringLiteral("/ea/lambda")).isEmpty());  // the message sits at μ only

    QTemporaryDir dir;
    const std::filesystem::path file = dir.filePath(QStringLiteral("bad.json")).toStdString();
    QVERIFY(!editor.saveTo(file));
    QVERIFY(!std::filesystem::exists(file));

    // Fixing the field clears the message and allows saving; the file loads back as edited.
    QVERIFY(editor.setField(QStringLiteral("/ea/mu"), QStringLiteral("5")));
    QVERIFY(editor.isValid());
    QVERIFY(editor.fieldError(QStringLiteral("/ea/mu")).isEmpty());
    QVERIFY(editor.saveTo(file));
    const recolab::evolution::Experiment loaded = recolab::evolution::loadExperiment(file);
    QCOMPARE(loaded.ea.mu, 5);
    QVERIFY(loaded == *editor.experiment());
  }

  void invalidMuBlocksLaunching() {
    ParameterEditor editor;
    recolab::widgets::RunController controller;
    recolab::widgets::RunPanel panel(controller, editor);
    QVERIFY(panel.startButton()->isEnabled());
    editor.setField(QStringLiteral("/ea/mu"), QStringLiteral("0"));
    QVERIFY(!panel.startButton()->isEnabled());
    QTemporaryDir dir;
    panel.setDatabaseFile(dir.filePath(QStringLiteral("run.db")));
    QVERIFY(!panel.startRun());
    QVERIFY(!controller.active());
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("run.db"))));
  }

  void typedAndRangeErrorsNameTheirField() {
    ParameterEditor editor;
    editor.setField(QStringLiteral("/sim/seconds"), QStringLiteral("abc"));
    QVERIFY(!editor.isValid());
    QVERIFY(editor.fieldError(QStringLiteral("/sim/seconds")).contains(QStringLiteral("not a number")));
    editor.setField(QStringLiteral("/sim/seconds"), QStringLiteral("8"));
    QVERIFY(editor.isValid());

    editor.setField(QStringLiteral("/ea/crossoverProbability"), QStringLiteral("1.5"));
    QVERIFY(!editor.isValid());
    QVERIFY(!editor.fieldError(QStringLiteral("/ea/crossoverProbability")).isEmpty());
    editor.setField(QStringLiteral("/ea/crossoverProbability"), QStringLiteral("0.5"));
    QVERIFY(editor.isValid());

    // (μ,λ) with λ < μ is refused at λ.
    editor.setField(QStringLiteral("/ea/strategy"), QStringLiteral("comma"));
    editor.setField(QStringLiteral("/ea/lambda"), QStringLiteral("3"));
    QVERIFY(!editor.isValid());
    QVERIFY(editor.fieldError(QStringLiteral("/ea/lambda")).contains(QStringLiteral("lambda >= mu")));
  }

  void goalFitnessNeedsAReachableGoal() {
    ParameterEditor editor;
    recolab::arena::Arena arena =
        recolab::arena::loadArena(RECOLAB_SOURCE_DIR "/arenas/thesis-obstacles.json");
    editor.setArena(arena);
    QVERIFY(editor.isValid());
    editor.setField(QStringLiteral("/fitness/name"), QStringLiteral("goal"));
    QVERIFY(!editor.isValid());  // no goal chosen yet
    QVERIFY(!editor.fieldError(QStringLiteral("/goal")).isEmpty());
    editor.setField(QStringLiteral("/goal"), QStringLiteral("C"));
    QVERIFY2(editor.isValid(), qPrintable(editor.fieldError(QStringLiteral("/goal"))));
    QCOMPARE(editor.experiment()->goal, std::string("C"));
    // A goal sealed off by a wall across the arena is refused, with the reason at /goal.
    recolab::arena::Obstacle wall;
    wall.y = -1.2;
    wall.sizeX = 4.0;
    wall.sizeY = 0.1;
    arena.obstacles.push_back(wall);
    editor.setArena(arena);
    QVERIFY(!editor.isValid());
    QVERIFY(editor.fieldError(QStringLiteral("/goal")).contains(QStringLiteral("reached")));
  }
};

}  // namespace

QTEST_MAIN(ParameterEditorTest)
#include "parameter_editor_test.moc"
