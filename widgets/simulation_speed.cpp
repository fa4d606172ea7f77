// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulation_speed.hpp"

#include <QCoreApplication>
#include <QMetaObject>
#include <QPointer>

#include "recolab/evolution/parameters.hpp"

namespace recolab::widgets {

namespace {
constexpr double kBudgetSeconds = 0.5;  ///< wall time of one measurement
}  // namespace

SimulationSpeed::SimulationSpeed(QObject* parent) : QObject(parent) {}

SimulationSpeed::~SimulationSpeed() {
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
}

SimulationSpeed& SimulationSpeed::instance() {
  static QPointer<SimulationSpeed> one;
  if (!one) one = new SimulationSpeed(QCoreApplication::instance());
  return *one;
}

QString SimulationSpeed::key(const evolution::Experiment& e) {
  const Json j = evolution::toJson(e);
  Json k = {{"sim", j["sim"]}, {"body", j["body"]}, {"brain", j["brain"]["kind"]}, {"arena", j["arena"]}};
  k["sim"].erase("seconds");  // the speed does not depend on how long an evaluation is
  return QString::fromStdString(k.dump());
}

std::optional<double> SimulationSpeed::speed(const QString& key) const {
  const auto it = speeds_.find(key);
  if (it == speeds_.end()) return std::nullopt;
  return *it;
}

void SimulationSpeed::request(const evolution::Experiment& e) {
  const QString k = key(e);
  if (speeds_.contains(k) || pending_.contains(k)) return;
  pending_.insert(k, true);
  workers_.emplace_back([this, k, e] {
    double s = 0.0;
    try {
      s = evolution::measureSimulationSpeed(e, kBudgetSeconds);
    } catch (const Error&) {
      s = 0.0;  // the robots could not be simulated: no estimate
    }
    QMetaObject::invokeMethod(
        this,
        [this, k, s] {
          pending_.remove(k);
          speeds_.insert(k, s);
          emit measured(k, s);
        },
        Qt::QueuedConnection);
  });
}

}  // namespace recolab::widgets
