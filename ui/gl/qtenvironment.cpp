#include "ui/gl/qtenvironment.h"

#include <QByteArray>
#include <QtGlobal>

#include <malloc.h>

#include <cerrno>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace ui {

namespace {

// llvmpipe allocates and frees multi-megabyte scene buffers every frame. glibc's malloc serves
// blocks above its mmap threshold (128 KiB at start) with mmap/munmap, i.e. fresh zeroed pages
// and page faults every frame, and only raises the threshold after a large mmap()ed block has
// been freed. Whether that happened depended on what the process did before its first frame
// (an in-process Assimp import did it; the child-process import does not), which made the cat
// scene's frame twice as slow (docs/performance.md). Fixed at glibc's own maxima instead
// (mmap 32 MiB, trim 2 × that), so every GL process behaves alike from the start.
void tuneAllocatorForGl()
{
    ::mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    ::mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);
}

void prepareRuntimeDir()
{
    if (!qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR"))
        return;
    const std::string dir = "/tmp/runtime-" + std::to_string(::getuid());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
        return;  // Qt falls back to its own default (and its warning)
    struct stat st
    { };
    // Only a directory we own with mode 0700, as the XDG spec (and Qt's check) requires.
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::getuid())
        return;
    if ((st.st_mode & 0777) != 0700 && ::chmod(dir.c_str(), 0700) != 0)
        return;
    qputenv("XDG_RUNTIME_DIR", QByteArray::fromStdString(dir));
}

}  // namespace

void prepareQtEnvironment()
{
    tuneAllocatorForGl();
    prepareRuntimeDir();
}

}  // namespace ui
