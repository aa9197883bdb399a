#include "ui/gl/qtenvironment.h"

#include <QByteArray>
#include <QtGlobal>

#include <cerrno>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace ui {

void prepareQtEnvironment()
{
    if (!qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR"))
        return;
    const std::string dir = "/tmp/runtime-" + std::to_string(::getuid());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
        return;  // Qt falls back to its own default (and its warning)
    struct stat st{};
    // Only a directory we own with mode 0700, as the XDG spec (and Qt's check) requires.
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid())
        return;
    if ((st.st_mode & 0777) != 0700 && ::chmod(dir.c_str(), 0700) != 0)
        return;
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
}

} // namespace ui
