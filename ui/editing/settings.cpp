#include "ui/editing/settings.h"

namespace ui {

namespace {

QString &applicationOverride()
{
    static QString name;
    return name;
}

}  // namespace

std::unique_ptr<QSettings> editorSettings()
{
    const QString &app = applicationOverride();
    return std::make_unique<QSettings>(QString::fromLatin1(kSettingsOrganization),
                                       app.isEmpty() ? QString::fromLatin1(kSettingsApplication) : app);
}

void setEditorSettingsApplication(const QString &name)
{
    applicationOverride() = name;
}

}  // namespace ui
