// envylight-gui [GRAPH.envy]: the node-graph editor (docs/gui.md).
#include <QApplication>

#include "app/gui/main_window.h"
#include "core/util/heap_reserve.h"

int main(int argc, char** argv) {
    envy::HeapReserve::start();  // fresh previews come from touched memory (core/util/heap_reserve.h)
    QApplication app(argc, argv);
    QApplication::setApplicationName("envyLight");
    envy::gui::MainWindow w;
    const QStringList args = QApplication::arguments();
    if (args.size() > 1) w.openFile(args[1]);
    w.show();
    const int rc = QApplication::exec();
    envy::HeapReserve::stop();
    return rc;
}
