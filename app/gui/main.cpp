// recolab: the workbench GUI.

#include <QApplication>
#include <QIcon>

#include "main_window.hpp"

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("recolab"));
  QApplication::setOrganizationName(QStringLiteral("ReCoLab"));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/recolab/recolab.svg")));
  recolab::widgets::MainWindow window;
  window.show();
  return QApplication::exec();
}
