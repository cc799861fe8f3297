// Application-wide shortcuts: the window's Ctrl shortcuts (Undo, Redo, Save, Save As, Open,
// New, Quit) act wherever the focus is in it. A text field or spin box claims Ctrl+Z and
// Ctrl+Shift+Z for its own text (a ShortcutOverride it accepts), so after typing a value the
// graph's undo did nothing; here those keys go to the window's actions instead. Plain keys
// (V, Delete, digits) stay the field's.
#include <QAction>
#include <QApplication>
#include <QKeyEvent>
#include <QMenuBar>

#include "app/gui/main_window.h"

namespace envy::gui {

namespace {

class AppShortcutFilter : public QObject {
public:
    explicit AppShortcutFilter(MainWindow* w) : QObject(w), window_(w) {}

    bool eventFilter(QObject* target, QEvent* e) override {
        if (e->type() != QEvent::ShortcutOverride) return false;
        auto* k = static_cast<QKeyEvent*>(e);
        if (!(k->modifiers() & Qt::ControlModifier)) return false;
        auto* w = qobject_cast<QWidget*>(target);
        if (!w || w->window() != window_) return false;
        const QKeySequence pressed(int(k->modifiers() & ~Qt::KeypadModifier) | k->key());
        for (QAction* a : window_->menuBar()->findChildren<QAction*>())
            for (const QKeySequence& s : a->shortcuts())
                if (s.matches(pressed) == QKeySequence::ExactMatch) {
                    // Not accepted and not delivered: the shortcut map then triggers the action.
                    k->ignore();
                    return true;
                }
        return false;
    }

private:
    MainWindow* window_;
};

}  // namespace

void MainWindow::installAppShortcuts() { qApp->installEventFilter(new AppShortcutFilter(this)); }

}  // namespace envy::gui
