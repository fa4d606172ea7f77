// SPDX-License-Identifier: GPL-3.0-or-later
// recolab: the workbench GUI.
//
//   recolab [FILE | --open FILE] [--view arena|parameters|population|plots|genealogy|3d]
//           [--group ea|body|brain|sim|fitness|learning|general] [--screenshot FILE.png]
//
// FILE is an experiment (.json), an arena (.json) or a run database (.db). --help and --version are answered
// before any GUI is created, so they work without a display. With --screenshot the window renders the view
// after loading (for 3d: once the replay is computed and a frame has been drawn), saves the PNG and exits:
// 0 on success, 1 if it failed, 2 for bad arguments.

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QIcon>
#include <QPixmap>
#include <QThreadPool>
#include <QTimer>
#include <cstdio>
#include <cstring>

#include "arena_editor.hpp"
#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "recolab/common/paths.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"

namespace {

constexpr int kPollMs = 100;  // readiness checks for --screenshot
constexpr int kScreenshotTimeoutMs = 180'000;
constexpr int kSettleMs = 300;  // after readiness: let layouts and the last paint happen

struct Options {
  QCommandLineOption open{
      QStringLiteral("open"),
      QStringLiteral("Experiment (.json), arena (.json) or run database (.db) to open; the "
                     "same as giving FILE."),
      QStringLiteral("file")};
  QCommandLineOption view{
      QStringLiteral("view"),
      QStringLiteral("View to show: arena, parameters, population, plots, genealogy, 3d."),
      QStringLiteral("name")};
  QCommandLineOption screenshot{QStringLiteral("screenshot"),
                                QStringLiteral("Render the view to a PNG and exit (0 written, 1 failed)."),
                                QStringLiteral("png")};
  QCommandLineOption preset{
      QStringLiteral("preset"),
      QStringLiteral("New experiment from this shipped preset (default, ch3, ch4, ch5)."),
      QStringLiteral("name")};
  QCommandLineOption group{
      QStringLiteral("group"),
      QStringLiteral("Parameters view: the group to show (ea, body, brain, sim, fitness, "
                     "learning, general)."),
      QStringLiteral("name")};
};

// The one description of the command line: --help, --version and the man page all come from it.
void describe(QCommandLineParser& parser, const Options& o) {
  parser.setApplicationDescription(
      QStringLiteral("ReCoLab workbench: co-evolution of modular robot bodies and brains.\n\n"
                     "Opens FILE if given: an experiment (.json), an arena (.json, shown in the arena editor "
                     "with the default experiment) or a run database (.db, with its plots, population and "
                     "genealogy). Without FILE it shows the start screen.\n\n"
                     "Exit status: 0 on success, 1 if FILE or the screenshot failed, 2 for bad arguments."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOptions({o.open, o.view, o.screenshot, o.preset, o.group});
  parser.addPositionalArgument(QStringLiteral("file"),
                               QStringLiteral("Experiment (.json), arena (.json) or run database (.db)."),
                               QStringLiteral("[file]"));
}

void setNames() {
  QCoreApplication::setApplicationName(QStringLiteral("recolab"));
  QCoreApplication::setOrganizationName(QStringLiteral("ReCoLab"));
  QCoreApplication::setApplicationVersion(QString::fromLatin1(recolab::version()));
}

// --help, --help-all, -h, -?, --version, -v: answered by a non-GUI application (no display, no platform
// plugin, nothing on stdout but the answer).
bool asksForInformation(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    for (const char* a : {"--help", "--help-all", "-h", "-?", "--version", "-v"}) {
      if (std::strcmp(argv[i], a) == 0) return true;
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options;
  if (asksForInformation(argc, argv)) {
    QCoreApplication info(argc, argv);
    setNames();
    QCommandLineParser parser;
    describe(parser, options);
    parser.process(info);  // prints the help or the version and exits
    return 0;
  }

  QApplication app(argc, argv);
  setNames();
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/recolab/recolab.svg")));

  QCommandLineParser parser;
  describe(parser, options);
  parser.process(app);
  const auto& [open, view, screenshot, preset, group] = options;
  const QStringList files = parser.positionalArguments();
  if (files.size() > 1 || (!files.isEmpty() && parser.isSet(open))) {
    std::fprintf(stderr, "recolab: give one file to open\n");
    return 2;
  }
  const QString file = parser.isSet(open) ? parser.value(open) : files.value(0);

  recolab::widgets::MainWindow window;
  if (parser.isSet(screenshot)) {  // nobody to ask or to show a message box to
    window.setCloseConfirmation([] { return true; });
    window.setErrorReporter([](const QString& title, const QString& text) {
      std::fprintf(stderr, "recolab: %s: %s\n", qPrintable(title), qPrintable(text));
      QApplication::exit(1);
    });
  }
  if (!file.isEmpty()) {
    if (!window.openFile(file)) return 1;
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
