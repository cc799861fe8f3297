#include "app/gui/unsaved_prompt.h"

#include <QMessageBox>
#include <QPushButton>

namespace envy::gui {

QMessageBox* makeUnsavedPrompt(QWidget* parent, const QString& name) {
    auto* box = new QMessageBox(QMessageBox::Warning, "Unsaved changes",
                                QString("Save the changes to %1 before closing it?").arg(name),
                                QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, parent);
    box->setInformativeText("Discard drops them; Cancel goes back to the graph.");
    box->setDefaultButton(QMessageBox::Save);
    box->setEscapeButton(QMessageBox::Cancel);
    box->button(QMessageBox::Discard)->setText("&Discard");  // never the default: Enter does not drop work
    return box;
}

UnsavedChoice askUnsavedChanges(QWidget* parent, const QString& name) {
    QMessageBox* box = makeUnsavedPrompt(parent, name);
    const int r = box->exec();
    delete box;
    if (r == QMessageBox::Save) return UnsavedChoice::Save;
    if (r == QMessageBox::Discard) return UnsavedChoice::Discard;
    return UnsavedChoice::Cancel;
}

}  // namespace envy::gui
