#include "main_window.hpp"

#include <QLabel>

namespace recolab::widgets {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("ReCoLab"));
  setCentralWidget(new QLabel(QStringLiteral("ReCoLab workbench"), this));
  resize(1280, 800);
}

}  // namespace recolab::widgets
