#include "ui/widgets/startupmeasure.h"

#include <QByteArray>
#include <QCoreApplication>
#include <QFile>
#include <QList>
#include <QTimer>

#include <time.h>
#include <unistd.h>

#include <cstdio>

namespace ui {

namespace {

/// Milliseconds since this process started: now (CLOCK_BOOTTIME) minus the start time the
/// kernel records in /proc/self/stat (field 22, in clock ticks since boot; 10 ms resolution).
double msSinceProcessStart()
{
    QFile stat(QStringLiteral("/proc/self/stat"));
    if (!stat.open(QIODevice::ReadOnly))
        return -1.0;
    const QByteArray text = stat.readAll();
    const int close = text.lastIndexOf(')');  // the command name may hold spaces
    const QList<QByteArray> fields = text.mid(close + 2).split(' ');
    if (fields.size() < 20)
        return -1.0;
    const double startTicks = fields[19].toDouble();  // field 22 = index 19 after "pid (comm)"
    timespec now {};
    clock_gettime(CLOCK_BOOTTIME, &now);
    return (double(now.tv_sec) + double(now.tv_nsec) * 1e-9 - startTicks / double(sysconf(_SC_CLK_TCK))) *
           1e3;
}

}  // namespace

void reportStartupOnce()
{
    static bool done = false;
    if (done)
        return;
    done = true;
    const QByteArray mode = qgetenv("PHONG_MEASURE_STARTUP");
    if (mode.isEmpty())
        return;
    std::fprintf(stderr, "startup to first frame: %.1f ms\n", msSinceProcessStart());
    if (mode == "exit")
        QTimer::singleShot(0, [] { QCoreApplication::quit(); });
}

}  // namespace ui
