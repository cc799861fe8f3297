#pragma once
/// \file The GUI tests' one way of waiting: run Qt's event loop until a condition holds.
#include <QApplication>
#include <QElapsedTimer>
#include <QThread>

#include <functional>

namespace envy::gui {

/// Runs the event loop until \p done or \p ms pass; returns done(). Generous by default: the
/// tests share two cores with each other, and a condition that holds returns at once.
inline bool waitFor(const std::function<bool()>& done, int ms = 20000) {
    QElapsedTimer t;
    t.start();
    while (!done() && t.elapsed() < ms) {
        QApplication::processEvents(QEventLoop::AllEvents, 10);
        QThread::msleep(2);
    }
    return done();
}

}  // namespace envy::gui
