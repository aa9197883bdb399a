// What a new user meets in the real MainWindow, beyond layout and inputs (layout_test,
// inputs_test): the live equation panel, the Help menu, the colour entry and the status bar's
// words. Needs a display (Xvfb) for the window and its GL viewport.
#include "core/io/modelimport.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/helpmenu.h"
#include "ui/mainwindow.h"
#include "ui/panels/equationpanel.h"
#include "ui/panels/materialpanel.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QColorDialog>
#include <QDeadlineTimer>
#include <QDialog>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMouseEvent>
#include <QPushButton>
#include <QRegularExpression>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QTimer>
#include <QUndoStack>

#include <gtest/gtest.h>

namespace {

class NewUser : public ::testing::Test
{
protected:
    void SetUp() override
    {
        gltest::showAndWaitForGl(m_window, *m_window.viewport());
        ASSERT_TRUE(m_window.viewport()->glReady()) << m_window.viewport()->glError().toStdString();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(&m_window));
        QApplication::processEvents();
    }
    ui::Document *doc() { return m_window.document(); }
    ui::Viewport *viewport() { return m_window.viewport(); }
    QString allLines() { return m_window.equationPanel()->lines().join(QLatin1Char('\n')); }
    bool probeCentre()
    {
        const QPointF centre(viewport()->width() / 2.0, viewport()->height() / 2.0);
        return viewport()->probeAt(centre);
    }

    ui::MainWindow m_window;
};

// ---- the live equation ---------------------------------------------------------------------

TEST_F(NewUser, equationPanelShowsTheEquationWithTheProbesValuesLightByLight)
{
    ASSERT_TRUE(probeCentre());
    const ui::Probe &probe = viewport()->probe();
    const core::Scene &scene = doc()->scene();
    const std::vector<ui::EquationLight> lights =
        ui::equationLights(scene, probe.material, probe.p, probe.n, probe.v);
    ASSERT_EQ(lights.size(), probe.lights.size());
    // The panel's numbers are the probe's (the CPU renderer's) numbers.
    glm::dvec3 sum(0.0);
    for (size_t i = 0; i < lights.size(); ++i) {
        EXPECT_EQ(lights[i].lightIndex, probe.lights[i].lightIndex);
        EXPECT_NEAR(glm::length(lights[i].terms.diffuse - probe.lights[i].terms.diffuse), 0.0, 1e-12);
        EXPECT_NEAR(glm::length(lights[i].terms.specular - probe.lights[i].terms.specular), 0.0, 1e-12);
        sum += lights[i].terms.sum();
        if (!lights[i].incident.ambient) {
            EXPECT_NEAR(lights[i].nl, glm::dot(probe.n, probe.lights[i].l), 1e-12);
            EXPECT_TRUE(allLines().contains(QStringLiteral("n·l = %1").arg(lights[i].nl, 0, 'f', 3)))
                << allLines().toStdString();
        }
    }
    EXPECT_NEAR(glm::length(sum - probe.total.sum()), 0.0, 1e-12);
    const QString text = allLines();
    EXPECT_TRUE(text.contains(QStringLiteral("f_att = 1 / (")));
    EXPECT_TRUE(text.contains(QStringLiteral("r·v = ")));
    EXPECT_TRUE(text.contains(QStringLiteral("d = ")));
    EXPECT_TRUE(text.contains(QStringLiteral("diffuse  = ")));
    EXPECT_TRUE(text.contains(QStringLiteral("specular = ")));
    EXPECT_TRUE(text.contains(QStringLiteral("I = Σ = (%1, ").arg(sum.x, 0, 'f', 3))) << text.toStdString();
    // Blinn-Phong: the panel says n·h.
    core::Shading s = scene.shading;
    s.reflection = core::Reflection::BlinnPhong;
    ASSERT_TRUE(doc()->setShading(s));
    EXPECT_TRUE(allLines().contains(QStringLiteral("n·h = ")));
    EXPECT_FALSE(allLines().contains(QStringLiteral("r·v = ")));
}

TEST_F(NewUser, equationFollowsTheProbePoint)
{
    ASSERT_TRUE(probeCentre());
    const QString before = allLines();
    const QPointF offCentre(viewport()->width() / 2.0 + 25.0, viewport()->height() / 2.0 - 20.0);
    ASSERT_TRUE(viewport()->probeAt(offCentre));
    EXPECT_NE(allLines(), before);
    viewport()->clearProbe();
    EXPECT_TRUE(allLines().contains(QStringLiteral("Ctrl+click")));
}

TEST_F(NewUser, draggingACoefficientInTheEquationEditsTheMaterialInOneUndoStep)
{
    ASSERT_TRUE(probeCentre());
    ui::EquationView *view = m_window.equationPanel()->view();
    const QRectF alpha = m_window.equationPanel()->numberRect(QStringLiteral("material:alpha"));
    ASSERT_FALSE(alpha.isEmpty());
    const double before = doc()->scene().objects[0].material.shininess;
    const int steps = doc()->undoStack()->count();
    const QPointF a = alpha.center(), b = a + QPointF(70, 0);
    QMouseEvent press(QEvent::MouseButtonPress, a, view->mapToGlobal(a), Qt::LeftButton, Qt::LeftButton,
                      Qt::NoModifier);
    QApplication::sendEvent(view, &press);
    for (int dx = 10; dx <= 70; dx += 10) {
        const QPointF m = a + QPointF(dx, 0);
        QMouseEvent move(QEvent::MouseMove, m, view->mapToGlobal(m), Qt::NoButton, Qt::LeftButton,
                         Qt::NoModifier);
        QApplication::sendEvent(view, &move);
    }
    QMouseEvent release(QEvent::MouseButtonRelease, b, view->mapToGlobal(b), Qt::LeftButton, Qt::NoButton,
                        Qt::NoModifier);
    QApplication::sendEvent(view, &release);
    const double after = doc()->scene().objects[0].material.shininess;
    EXPECT_NEAR(after, before * std::exp(0.7), 1e-6 * before);         // right = larger, e^(0.01·dx)
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);                 // one drag, one step
    EXPECT_TRUE(allLines().contains(QString::number(after, 'g', 4)));  // the panel follows
    // The probe's specular (re-evaluated) uses the new α.
    EXPECT_DOUBLE_EQ(viewport()->probe().material.shininess, after);
    doc()->undoStack()->undo();
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, before);
}

TEST_F(NewUser, equationDockIsInTheWindow)
{
    auto *dock = m_window.findChild<QDockWidget *>(QStringLiteral("equationDock"));
    ASSERT_NE(dock, nullptr);
    EXPECT_EQ(m_window.dockWidgetArea(dock), Qt::RightDockWidgetArea);
}

// ---- Help ------------------------------------------------------------------------------------

TEST_F(NewUser, helpMenuHasTheGuideOnF1TheShortcutsAndAboutWithVersions)
{
    auto *helpMenu = m_window.menuBar()->findChild<QMenu *>(QStringLiteral("helpMenu"));
    ASSERT_NE(helpMenu, nullptr);
    ui::HelpMenu *help = m_window.findChild<ui::HelpMenu *>();
    ASSERT_NE(help, nullptr);
    EXPECT_TRUE(help->userGuideAction()->shortcuts().contains(QKeySequence(Qt::Key_F1)));
    const QString about = help->aboutText();
    EXPECT_TRUE(about.contains(QString::fromLatin1(qVersion())));
    EXPECT_TRUE(about.contains(QString::fromStdString(core::assimpVersion())));
    EXPECT_FALSE(viewport()->glRendererName().isEmpty());
    EXPECT_TRUE(about.contains(viewport()->glRendererName().toHtmlEscaped()));
    const QString keys = help->shortcutsHtml();
    for (const char *k : {"Ctrl+Z", "F4", "F6", "F1", "Ctrl+O"})
        EXPECT_TRUE(keys.contains(QLatin1String(k))) << k;
}

TEST_F(NewUser, userGuideIsRenderedInTheAppAndItsLinksWork)
{
    ui::HelpMenu *help = m_window.findChild<ui::HelpMenu *>();
    ASSERT_NE(help, nullptr);
    m_window.activateWindow();
    QApplication::setActiveWindow(&m_window);
    QTest::keyClick(&m_window, Qt::Key_F1);  // F1 opens it
    QApplication::processEvents();
    auto *guide = m_window.findChild<QDialog *>(QStringLiteral("userGuide"));
    ASSERT_NE(guide, nullptr);
    EXPECT_TRUE(guide->isVisible());
    QTextBrowser *browser = help->showUserGuide();
    EXPECT_TRUE(browser->toPlainText().contains(QStringLiteral("user guide"), Qt::CaseInsensitive));
    EXPECT_TRUE(browser->toPlainText().contains(QStringLiteral("Reset Layout")));
    browser->setSource(QUrl(QStringLiteral("scene-format.md")));  // a link of the guide
    EXPECT_TRUE(browser->toPlainText().contains(QStringLiteral("phong-scene")));
    guide->close();
}

TEST_F(NewUser, statusBarSpeaksTheUsersWords)
{
    viewport()->update();
    const QDeadlineTimer deadline(3000);
    while (viewport()->paintCount() == 0 && !deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 20);
    ASSERT_GT(viewport()->paintCount(), 0);
    static const QRegularExpression variantKey(QStringLiteral(R"(A\d+P\d+D\d+S\d+)"));
    static const QRegularExpression jsonPath(QStringLiteral(R"((lights|objects)\[\d+\])"));
    for (QLabel *label : m_window.statusBar()->findChildren<QLabel *>()) {
        EXPECT_FALSE(variantKey.match(label->text()).hasMatch()) << label->text().toStdString();
        EXPECT_FALSE(jsonPath.match(label->text()).hasMatch()) << label->text().toStdString();
    }
}

// ---- colour ---------------------------------------------------------------------------------

TEST_F(NewUser, colourTakesFloatsPerChannelBesideTheSwatch)
{
    auto *material = m_window.findChild<ui::MaterialPanel *>();
    ASSERT_NE(material, nullptr);
    ui::ColorField *kd = material->colorFieldControl(1);
    ASSERT_NE(kd, nullptr);
    EXPECT_EQ(kd->text(), ui::ColorField::format(doc()->scene().objects[0].material.kd));
    const int steps = doc()->undoStack()->count();
    kd->setFocus();
    kd->selectAll();
    QTest::keyClicks(kd, QStringLiteral("0.2, 0.4, 6e-1"));
    QTest::keyClick(kd, Qt::Key_Return);
    EXPECT_EQ(doc()->scene().objects[0].material.kd, core::Color(0.2, 0.4, 0.6));
    EXPECT_EQ(doc()->undoStack()->count(), steps + 1);
    // Bad text: shown as such, nothing applied, the reason said.
    kd->selectAll();
    QTest::keyClicks(kd, QStringLiteral("0.2, x, 1"));
    QTest::keyClick(kd, Qt::Key_Return);
    EXPECT_EQ(doc()->scene().objects[0].material.kd, core::Color(0.2, 0.4, 0.6));
    EXPECT_TRUE(kd->isInvalid());
    EXPECT_TRUE(m_window.statusBar()->currentMessage().contains(QStringLiteral("not a number")));
    // The swatch's colour rule is scoped to the button (the tooltip keeps the palette's
    // colours), and the tooltip gives the numbers.
    ui::ColorButton *swatch = material->colorControl(1);
    EXPECT_TRUE(swatch->styleSheet().startsWith(QStringLiteral("QPushButton {")));
    EXPECT_TRUE(swatch->toolTip().contains(QStringLiteral("0.200, 0.400, 0.600")));
}

TEST_F(NewUser, theColourDialogKeepsThePlatformsButtonColours)
{
    auto *material = m_window.findChild<ui::MaterialPanel *>();
    ASSERT_NE(material, nullptr);
    ui::ColorButton *swatch = material->colorControl(1);
    swatch->setColor(QColor(255, 0, 0));
    int buttons = 0, redButtons = 0;
    QStringList leaks;
    bool seen = false;
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, [&] {
        auto *dialog = qobject_cast<QColorDialog *>(QApplication::activeModalWidget());
        if (!dialog || !dialog->isVisible())
            return;
        poll.stop();
        seen = true;
        QApplication::processEvents();
        for (QWidget *w = dialog->parentWidget(); w; w = w->parentWidget())
            if (w->styleSheet().contains(QStringLiteral("background-color")))
                leaks << w->metaObject()->className();
        for (QPushButton *b : dialog->findChildren<QPushButton *>()) {
            if (!b->isVisible())
                continue;
            ++buttons;
            const QImage img = b->grab().toImage();
            int red = 0;
            for (int y = 0; y < img.height(); ++y)
                for (int x = 0; x < img.width(); ++x) {
                    const QColor c = img.pixelColor(x, y);
                    red += c.red() > 200 && c.green() < 60 && c.blue() < 60 ? 1 : 0;
                }
            redButtons += red > img.width() * img.height() / 3 ? 1 : 0;
        }
        dialog->reject();
    });
    poll.start(20);
    swatch->click();
    ASSERT_TRUE(seen);
    EXPECT_GT(buttons, 0);
    EXPECT_EQ(redButtons, 0) << "the swatch's colour leaks into the dialog's buttons";
    EXPECT_TRUE(leaks.isEmpty()) << leaks.join(QLatin1Char(' ')).toStdString();
}

}  // namespace

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();  // test discovery needs no display
    QTemporaryDir config;  // the window's layout lives in QSettings: keep the tests' away from the user's
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    QApplication app(argc, argv);
    return RUN_ALL_TESTS();
}
