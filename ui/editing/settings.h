#pragma once
// The editor's one settings store: QSettings organisation "PhongEditor", application
// "Phong Editor" (on Linux ~/.config/PhongEditor/Phong Editor.conf). Everything the editor
// remembers goes there: the window geometry and dock layout, recent files, the model size cap
// (a recovery file's origin lives beside it: ui::RecoveryStore). Nothing calls QSettings() directly, whose location would
// follow QCoreApplication's names instead.
#include <QSettings>
#include <QString>

#include <memory>

namespace ui {

inline constexpr const char *kSettingsOrganization = "PhongEditor";
inline constexpr const char *kSettingsApplication = "Phong Editor";

/// The settings store (a new QSettings object on it; cheap, Qt shares the file's cache).
std::unique_ptr<QSettings> editorSettings();

/// Tests only: gives this process a store of its own (application `name`, same
/// organisation), so parallel test processes do not share recent files or settings.
/// An empty name restores kSettingsApplication.
void setEditorSettingsApplication(const QString &name);

}  // namespace ui
