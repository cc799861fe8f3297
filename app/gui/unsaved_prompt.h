#pragma once
/// \file The unsaved-changes prompt of New, Open and Quit: Save (the default: Enter saves),
/// Discard, Cancel (Escape).
#include <QString>

class QMessageBox;
class QWidget;

namespace envy::gui {

enum class UnsavedChoice { Save, Discard, Cancel };

/// The prompt for the graph named \p name, not yet shown (tests inspect it).
QMessageBox* makeUnsavedPrompt(QWidget* parent, const QString& name);

/// Shows the prompt modally and returns the choice (closing the box is Cancel).
UnsavedChoice askUnsavedChanges(QWidget* parent, const QString& name);

}  // namespace envy::gui
