// recolab: the workbench GUI.
//
//   recolab [--open EXPERIMENT.json|RUN.db] [--view arena|parameters|population|plots|genealogy|3d]
//           [--group ea|body|brain|sim|fitness|learning|general] [--screenshot FILE.png]
//
// With --screenshot the window renders the view after loading (for 3d: once the replay is computed and a
// frame has been drawn), saves the PNG and exits: 0 on success, 1 if it failed, 2 for bad arguments.

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QIcon>
#include <QPixmap>
#include <QThreadPool>
#include <QTimer>
#include <cstdio>

#include "arena_editor.hpp"
#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"

namespace {

constexpr int kPollMs = 100;  // readiness checks for --screenshot
constexpr int kScreenshotTimeoutMs = 180'000;
constexpr int kSettleMs = 300;  // after readiness: let layouts and the last paint happen

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("recolab"));
  QApplication::setOrganizationName(QStringLiteral("ReCoLab"));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/recolab/recolab.svg")));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("ReCoLab workbench: co-evolution of modular robots"));
  parser.addHelpOption();
  const QCommandLineOption open(QStringLiteral("open"),
                                QStringLiteral("Experiment (.json) or run database (.db)."),
                                QStringLiteral("file"));
  const QCommandLineOption view(
      QStringLiteral("view"),
      QStringLiteral("View to show: arena, parameters, population, plots, genealogy, 3d."),
      QStringLiteral("name"));
  const QCommandLineOption screenshot(QStringLiteral("screenshot"),
                                      QStringLiteral("Render the view to a PNG and exit."),
                                      QStringLiteral("png"));
  const QCommandLineOption preset(QStringLiteral("preset"),
                                  QStringLiteral("New experiment from this preset."), QStringLiteral("name"));
  const QCommandLineOption group(
      QStringLiteral("group"),
      QStringLiteral("Parameters view: the group to show (ea, body, brain, sim, fitness, "
                     "learning, general)."),
      QStringLiteral("name"));
  parser.addOptions({open, view, screenshot, preset, group});
  parser.process(app);

  recolab::widgets::MainWindow window;
  if (parser.isSet(screenshot)) window.setCloseConfirmation([] { return true; });  // nobody to ask
  if (parser.isSet(open)) {
    if (!window.openFile(parser.value(open))) return 1;
  } else if (parser.isSet(preset) || parser.isSet(view)) {
    window.newFromPreset(parser.isSet(preset) ? parser.value(preset) : QStringLiteral("default"));
  }
  const QString viewName = parser.value(view);
  if (parser.isSet(view) && !window.showView(viewName)) {
    std::fprintf(stderr, "recolab: unknown view '%s'\n", qPrintable(viewName));
    return 2;
  }
  if (parser.isSet(group)) window.parameterEditor()->showGroup(parser.value(group));
  window.show();
  if (!parser.isSet(screenshot)) return QApplication::exec();

  // Headless rendering: poll until everything the view needs has arrived, then grab the window.
  const QString png = parser.value(screenshot);
  QElapsedTimer clock;
  clock.start();
  long long framesAtReady = -1;
  int status = 1;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (clock.elapsed() > kScreenshotTimeoutMs) {
      std::fprintf(stderr, "recolab: timed out waiting for the view to be ready\n");
      QApplication::exit(1);
      return;
    }
    if (window.loading() || window.arenaEditor()->planning()) return;
    if (viewName == QLatin1String("3d")) {
      recolab::widgets::ReplayPanel* replay = window.replayPanel();
      if (replay->isBusy() || !replay->isReady()) return;
      if (framesAtReady < 0) framesAtReady = replay->view()->framesRendered();
      replay->view()->update();
      if (replay->view()->framesRendered() <= framesAtReady) return;  // a frame drawn after the replay
    }
    poll.stop();
    QTimer::singleShot(kSettleMs, [&] {
      const QPixmap image = window.grab();
      status = !image.isNull() && image.save(png) ? 0 : 1;
      if (status != 0) std::fprintf(stderr, "recolab: cannot write %s\n", qPrintable(png));
      QApplication::exit(status);
    });
  });
  poll.start(kPollMs);
  const int code = QApplication::exec();
  window.controller().stop();
  window.controller().waitForFinished(kScreenshotTimeoutMs);
  QThreadPool::globalInstance()->waitForDone();
  return code;
}
