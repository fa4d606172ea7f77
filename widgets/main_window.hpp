#pragma once
// The workbench's main window: hosts the views; wiring only, no logic of its own.

#include <QMainWindow>

namespace recolab::widgets {

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
};

}  // namespace recolab::widgets
