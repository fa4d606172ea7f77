// SPDX-License-Identifier: GPL-3.0-or-later
// recolab: the workbench GUI.
//
//   recolab [FILE | --open FILE] [--view arena|parameters|population|plots|genealogy|3d|study]
//           [--group ea|body|brain|sim|fitness|learning|general] [--robot ID] [--screenshot FILE.png]
//           [--record VIDEO.mp4|.webm|.gif [--seconds S] [--size WxH] [--fps N]] [--printed-parts]
//
// FILE is an experiment (.json), an arena (.json), a run database (.db) or a study directory (with
// study.json, as `recolab-cli study` writes it: shown in the study view). --help and --version are answered
// before any GUI is created, so they work without a display. With --screenshot the window renders the view
// after loading (for 3d: once the replay is computed and a frame has been drawn), saves the PNG and exits;
// with --record it replays the robot (--robot, else the best of the last generation) in the 3D view and
// writes the video through ffmpeg, then exits: 0 on success, 1 if it failed, 2 for bad arguments.

#include <QApplication>
#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QIcon>
#include <QPixmap>
#include <QThreadPool>
#include <QTimer>
#include <cstdio>
#include <cstring>
#include <optional>

#include "arena_editor.hpp"
#include "main_window.hpp"
#include "parameter_editor.hpp"
#include "recolab/common/paths.hpp"
#include "replay_panel.hpp"
#include "robot_view_3d.hpp"
#include "video_encoder.hpp"

namespace {

constexpr int kPollMs = 100;  // readiness checks for --screenshot
constexpr int kScreenshotTimeoutMs = 180'000;
constexpr int kSettleMs = 300;  // after readiness: let layouts and the last paint happen

struct Options {
  QCommandLineOption open{
      QStringLiteral("open"),
      QStringLiteral("Experiment (.json), arena (.json), run database (.db) or study directory to "
                     "open; the same as giving FILE."),
      QStringLiteral("file")};
  QCommandLineOption view{
      QStringLiteral("view"),
      QStringLiteral("View to show: arena, parameters, population, plots, genealogy, 3d, study."),
      QStringLiteral("name")};
  QCommandLineOption screenshot{QStringLiteral("screenshot"),
                                QStringLiteral("Render the view to a PNG and exit (0 written, 1 failed)."),
                                QStringLiteral("png")};
  QCommandLineOption preset{
      QStringLiteral("preset"),
      QStringLiteral("New experiment from this shipped preset (default, ch3, ch4, ch5)."),
      QStringLiteral("name")};
  QCommandLineOption robot{
      QStringLiteral("robot"),
      QStringLiteral("Run database: select this robot (its id, as in the population table) instead of the "
                     "best of the last generation."),
      QStringLiteral("id")};
  QCommandLineOption record{
      QStringLiteral("record"),
      QStringLiteral("Replay the robot in 3D, write the replay as a video (.mp4, .webm or .gif, through the "
                     "ffmpeg program) and exit (0 written, 1 failed)."),
      QStringLiteral("video")};
  QCommandLineOption seconds{QStringLiteral("seconds"),
                             QStringLiteral("--record: simulated seconds from the start (default: the whole "
                                            "replay)."),
                             QStringLiteral("s")};
  QCommandLineOption size{QStringLiteral("size"),
                          QStringLiteral("--record: video size in pixels, even numbers (default 1280x720)."),
                          QStringLiteral("WxH")};
  QCommandLineOption fps{QStringLiteral("fps"),
                         QStringLiteral("--record: frames per second of simulated time (default 30)."),
                         QStringLiteral("n")};
  QCommandLineOption printedParts{
      QStringLiteral("printed-parts"),
      QStringLiteral("3D view and --record: draw the printed parts and servos as built (RoboGen's designs) "
                     "instead of the simulated boxes (key P in the replay).")};
  QCommandLineOption group{
      QStringLiteral("group"),
      QStringLiteral("Parameters view: the group to show (ea, body, brain, sim, fitness, "
                     "learning, general)."),
      QStringLiteral("name")};
};

// The one description of the command line: --help, --version and the man page all come from it.
void describe(QCommandLineParser& parser, const Options& o) {
  parser.setApplicationDescription(QStringLiteral(
      "ReCoLab workbench: co-evolution of modular robot bodies and brains.\n\n"
      "Opens FILE if given: an experiment (.json), an arena (.json, shown in the arena editor "
      "with the default experiment) or a run database (.db, with its plots, population and "
      "genealogy) or a study directory (written by recolab-cli study: its cells compared, live while "
      "it runs). Without FILE it shows the start screen.\n\n"
      "With --screenshot or --record it runs without anyone at the screen; on a machine without a "
      "display, under a virtual one (xvfb-run -a recolab ...). --record needs the ffmpeg program "
      "(Debian package ffmpeg).\n\n"
      "Exit status: 0 on success, 1 if FILE, the screenshot or the video failed, 2 for bad "
      "arguments."));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addOptions({o.open, o.view, o.screenshot, o.preset, o.group, o.robot, o.record, o.seconds, o.size,
                     o.fps, o.printedParts});
  parser.addPositionalArgument(QStringLiteral("file"),
                               QStringLiteral("Experiment (.json), arena (.json), run database (.db) or "
                                              "study directory."),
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

// The --record options as VideoOptions; an error message for a bad value.
std::optional<recolab::widgets::VideoOptions> videoOptions(const QCommandLineParser& parser, const Options& o,
                                                           QString* error) {
  recolab::widgets::VideoOptions v;
  if (parser.isSet(o.seconds)) {
    bool ok = false;
    v.seconds = parser.value(o.seconds).toDouble(&ok);
    if (!ok || !(v.seconds > 0.0)) {
      *error = QStringLiteral("--seconds %1: give a positive number of seconds").arg(parser.value(o.seconds));
      return std::nullopt;
    }
  }
  if (parser.isSet(o.size)) {
    const QStringList wh = parser.value(o.size).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    if (wh.size() == 2) v.size = QSize(wh[0].toInt(&okW), wh[1].toInt(&okH));
    if (!okW || !okH || v.size.width() < 2 || v.size.height() < 2 || v.size.width() % 2 != 0 ||
        v.size.height() % 2 != 0) {
      *error = QStringLiteral("--size %1: give WIDTHxHEIGHT in pixels, both even (e.g. 640x480)")
                   .arg(parser.value(o.size));
      return std::nullopt;
    }
  }
  if (parser.isSet(o.fps)) {
    bool ok = false;
    v.fps = parser.value(o.fps).toInt(&ok);
    if (!ok || v.fps < 1 || v.fps > 240) {
      *error = QStringLiteral("--fps %1: give 1 to 240 frames per second").arg(parser.value(o.fps));
      return std::nullopt;
    }
  }
  return v;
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
  // The icon is compiled into the static widgets library; a static library's resources must be registered.
  Q_INIT_RESOURCE(resources);
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/recolab/recolab.svg")));

  QCommandLineParser parser;
  describe(parser, options);
  parser.process(app);
  const auto& [open, view, screenshot, preset, robot, record, seconds, size, fps, printedParts, group] =
      options;
  const QStringList files = parser.positionalArguments();
  if (files.size() > 1 || (!files.isEmpty() && parser.isSet(open))) {
    std::fprintf(stderr, "recolab: give one file to open\n");
    return 2;
  }
  const QString file = parser.isSet(open) ? parser.value(open) : files.value(0);
  const bool recording = parser.isSet(record);
  if (recording && parser.isSet(screenshot)) {
    std::fprintf(stderr, "recolab: give --screenshot or --record, not both\n");
    return 2;
  }
  if (recording && parser.isSet(view) && parser.value(view) != QLatin1String("3d")) {
    std::fprintf(stderr, "recolab: --record shows the 3d view\n");
    return 2;
  }
  QString problem;
  const std::optional<recolab::widgets::VideoOptions> video = videoOptions(parser, options, &problem);
  if (!video) {
    std::fprintf(stderr, "recolab: %s\n", qPrintable(problem));
    return 2;
  }
  if (recording) {
    problem = recolab::widgets::VideoEncoder::checkFileName(parser.value(record));
    if (problem.isEmpty() && !file.endsWith(QLatin1String(".db")))
      problem = QStringLiteral("--record needs a run database (--open RUN.db)");
    if (!problem.isEmpty()) {
      std::fprintf(stderr, "recolab: %s\n", qPrintable(problem));
      return 2;
    }
    if (recolab::widgets::VideoEncoder::findFfmpeg().isEmpty()) {  // before minutes of replaying
      std::fprintf(stderr,
                   "recolab: video export needs the program 'ffmpeg', which is not installed (not found in "
                   "PATH); on Debian or Ubuntu install the package 'ffmpeg'\n");
      return 1;
    }
  }
  quint64 robotId = 0;
  if (parser.isSet(robot)) {
    bool ok = false;
    robotId = parser.value(robot).toULongLong(&ok);
    if (!ok || robotId == 0) {
      std::fprintf(stderr, "recolab: --robot %s: give a robot id (a positive number)\n",
                   qPrintable(parser.value(robot)));
      return 2;
    }
  }
  const bool headless = parser.isSet(screenshot) || recording;
  if ((recording || parser.value(view) == QLatin1String("3d")) &&
      QGuiApplication::platformName() == QLatin1String("offscreen")) {
    // Qt's offscreen platform has no OpenGL windows: the 3D view cannot be created there.
    std::fprintf(stderr,
                 "recolab: the 3D view needs an OpenGL display, which the 'offscreen' platform does not "
                 "have; run under a (virtual) X display, e.g. xvfb-run -a recolab ...\n");
    return 1;
  }

  recolab::widgets::MainWindow window;
  if (headless) {  // nobody to ask or to show a message box to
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
  const QString viewName = recording ? QStringLiteral("3d") : parser.value(view);
  if ((parser.isSet(view) || recording) && !window.showView(viewName)) {
    std::fprintf(stderr, "recolab: unknown view '%s'\n", qPrintable(viewName));
    return 2;
  }
  if (parser.isSet(group)) window.parameterEditor()->showGroup(parser.value(group));
  if (parser.isSet(printedParts)) window.replayPanel()->setPrintedParts(true);
  window.show();
  if (!headless) {
    if (robotId != 0) {  // once the run database has been read
      auto* selectOnce = new QTimer(&window);
      QObject::connect(selectOnce, &QTimer::timeout, [&window, selectOnce, robotId] {
        if (window.loading()) return;
        selectOnce->stop();
        window.selectRobot(robotId);
      });
      selectOnce->start(kPollMs);
    }
    return QApplication::exec();
  }

  // Headless rendering: poll until everything the view needs has arrived, then grab the window or record.
  const QString png = parser.value(screenshot);
  if (viewName ==
      QLatin1String("3d")) {  // a replay that fails would otherwise be waited for until the timeout
    QObject::connect(window.replayPanel(), &recolab::widgets::ReplayPanel::replayFailed,
                     [](const QString& why) {
                       std::fprintf(stderr, "recolab: the replay failed: %s\n", qPrintable(why));
                       QApplication::exit(1);
                     });
  }
  QElapsedTimer clock;
  clock.start();
  long long framesAtReady = -1;
  bool robotChosen = robotId == 0;
  int status = 1;
  QTimer poll;
  QObject::connect(&poll, &QTimer::timeout, [&] {
    if (clock.elapsed() > kScreenshotTimeoutMs) {
      std::fprintf(stderr, "recolab: timed out waiting for the view to be ready\n");
      QApplication::exit(1);
      return;
    }
    if (window.loading() || window.arenaEditor()->planning()) return;
    if (!robotChosen) {
      window.selectRobot(robotId);
      if (window.selectedRobot() != robotId) {
        std::fprintf(stderr, "recolab: robot %llu is not in %s\n", static_cast<unsigned long long>(robotId),
                     qPrintable(file));
        QApplication::exit(1);
        return;
      }
      robotChosen = true;
      return;
    }
    if (viewName == QLatin1String("3d")) {
      recolab::widgets::ReplayPanel* replay = window.replayPanel();
      if (replay->isBusy() || !replay->isReady()) return;
      if (framesAtReady < 0) framesAtReady = replay->view()->framesRendered();
      replay->view()->update();
      if (replay->view()->framesRendered() <= framesAtReady) return;  // a frame drawn after the replay
    }
    poll.stop();
    if (recording) {
      QTimer::singleShot(0, [&] {
        QString error;
        const QString out =
            parser.value(options.record);  // not the binding: lambdas capture none before C++20
        int last = -1;
        const bool ok = window.replayPanel()->recordVideo(out, *video, &error, [&last](int done, int total) {
          const int percent = 100 * done / total;
          if (percent / 10 != last / 10) std::fprintf(stderr, "recolab: recording %d%%\n", percent);
          last = percent;
          return true;
        });
        if (!ok) std::fprintf(stderr, "recolab: %s: %s\n", qPrintable(out), qPrintable(error));
        QApplication::exit(ok ? 0 : 1);
      });
      return;
    }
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
