// `phong-bench interact` (app/bench/interact.h): it opens the real window, drives both gestures
// through real input and reports frames timed at the swap. Nothing here asserts a time: only
// that the figures exist and agree with each other, and that the gestures changed the scene.
#include "support/gltestsupport.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProcessEnvironment>
#include <QTemporaryDir>

#include <gtest/gtest.h>

namespace {

struct BenchRun
{
    int exitCode = -1;
    QByteArray out;
    QByteArray err;
};

BenchRun runInteract(const QStringList &args)
{
    QProcess p;
    p.setProgram(QStringLiteral(PHONG_BIN_DIR "/phong-bench"));
    p.setArguments(QStringList {QStringLiteral("interact")} + args);
    p.start();
    BenchRun r;
    if (!p.waitForFinished(180000)) {
        p.kill();
        p.waitForFinished();
        return r;
    }
    r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
    r.out = p.readAllStandardOutput();
    r.err = p.readAllStandardError();
    return r;
}

void expectSaneGesture(const QJsonObject &g, const char *name)
{
    SCOPED_TRACE(name);
    ASSERT_FALSE(g.isEmpty());
    EXPECT_GT(g[QStringLiteral("frames")].toInt(), 1);
    EXPECT_GT(g[QStringLiteral("inputs")].toInt(), 0);
    EXPECT_GT(g[QStringLiteral("edits")].toInt(), 0);
    const double median = g[QStringLiteral("interval_ms_median")].toDouble(-1.0);
    const double p95 = g[QStringLiteral("interval_ms_p95")].toDouble(-1.0);
    EXPECT_GT(median, 0.0);
    EXPECT_GE(p95, median);
    const double latency = g[QStringLiteral("latency_ms_median")].toDouble(-1.0);
    EXPECT_GT(latency, 0.0);
    EXPECT_GE(g[QStringLiteral("latency_ms_p95")].toDouble(-1.0), latency);
    EXPECT_GE(g[QStringLiteral("other_swaps")].toInt(), 0);
    // The status bar measures real intervals, and is refreshed at most every 250 ms (1 s here).
    EXPECT_GT(g[QStringLiteral("status_fps")].toDouble(), 0.0);
    EXPECT_LE(g[QStringLiteral("status_updates")].toInt(), 1000 / 250 + 2);
}

TEST(InteractBench, drivesAlphaDragAndOrbitThroughTheWindowAndReportsSwapTimedFrames)
{
    const BenchRun r =
        runInteract({QStringLiteral("--size"), QStringLiteral("1366x768"), QStringLiteral("--seconds"),
                     QStringLiteral("1"), QStringLiteral("--warmup"), QStringLiteral("0.5")});
    ASSERT_EQ(r.exitCode, 0) << r.err.toStdString();
    QJsonParseError error;
    const QJsonDocument doc = QJsonDocument::fromJson(r.out.trimmed(), &error);
    ASSERT_EQ(error.error, QJsonParseError::NoError) << r.out.toStdString();
    ASSERT_EQ(r.out.trimmed().count('\n'), 0) << "one JSON line";
    const QJsonObject o = doc.object();
    EXPECT_EQ(o[QStringLiteral("window")].toString(), QStringLiteral("1366x768"));
    EXPECT_EQ(o[QStringLiteral("viewport")].toString(), QStringLiteral("widget"));
    const QJsonObject alpha = o[QStringLiteral("alpha")].toObject();
    const QJsonObject orbit = o[QStringLiteral("orbit")].toObject();
    expectSaneGesture(alpha, "alpha");
    expectSaneGesture(orbit, "orbit");
    // The slider drag changed the selected object's α, the drag in the view turned the camera.
    EXPECT_GT(alpha[QStringLiteral("alpha_max")].toDouble(), alpha[QStringLiteral("alpha_min")].toDouble());
    EXPECT_GT(orbit[QStringLiteral("orbit_deg")].toDouble(), 1.0);
}

TEST(InteractBench, badArgumentsAreOneLineAndExitTwoWithoutOpeningAWindow)
{
    const BenchRun r = runInteract({QStringLiteral("--gesture"), QStringLiteral("spin")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.out.isEmpty());
    EXPECT_EQ(r.err.trimmed().count('\n'), 0) << r.err.toStdString();
    EXPECT_TRUE(r.err.contains("--gesture")) << r.err.toStdString();
}

TEST(InteractBench, anUnreadableSceneIsBadInputNamingTheFile)
{
    QTemporaryDir dir;
    const QString missing = dir.filePath(QStringLiteral("missing.json"));
    const BenchRun r = runInteract({missing});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_TRUE(r.err.contains("missing.json")) << r.err.toStdString();
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, false, "interact_test");
}
