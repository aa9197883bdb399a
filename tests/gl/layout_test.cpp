// The window as a new user meets it on the screen they have: it fits the available area, the
// viewport keeps at least half the width, no dock makes the window taller than the screen
// (Accuracy included: the status bar stays on screen), the user's layout is remembered and
// View → Reset Layout brings the default back. Runs in a real window under Xvfb; ctest runs
// it twice, on the suite's 1920x1080 screen and on its own 1366x768 Xvfb (layout-1366x768),
// where PHONG_EXPECT_SCREEN says which screen the test must find.
#include "support/gltestsupport.h"
#include "ui/editing/settings.h"
#include "ui/editorpanels.h"
#include "ui/mainwindow.h"
#include "ui/widgets/briefcombobox.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QAction>
#include <QApplication>
#include <QDeadlineTimer>
#include <QComboBox>
#include <QDockWidget>
#include <QLineEdit>
#include <QMenuBar>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QStyleOptionComboBox>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>

#include <gtest/gtest.h>

#include <typeinfo>

namespace {

std::unique_ptr<QSettings> layoutSettings()
{
    return ui::editorSettings();
}

void settle(int ms = 300)
{
    const QDeadlineTimer deadline(ms);
    while (!deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 20);
}

QRect available()
{
    return QGuiApplication::primaryScreen()->availableGeometry();
}

QRect globalRect(const QWidget *w)
{
    return QRect(w->mapToGlobal(QPoint(0, 0)), w->size());
}

// Shown as phong-editor shows it (no resize: the window fits itself), GL ready.
void showAsTheEditorDoes(ui::MainWindow &window)
{
    gltest::showAndWaitForGl(window, *window.viewport());
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    settle();
}

class Layout : public ::testing::Test
{
protected:
    void SetUp() override { layoutSettings()->clear(); }
    void TearDown() override { layoutSettings()->clear(); }
};

TEST(LayoutGeometry, defaultGeometryFitsAndIsCentredOnCommonScreens)
{
    for (const QRect screen : {QRect(0, 0, 1366, 768), QRect(0, 0, 1920, 1080), QRect(0, 0, 1280, 800),
                               QRect(1920, 0, 2560, 1410)}) {
        const QRect r = ui::WindowLayout::defaultGeometry(screen);
        EXPECT_TRUE(screen.contains(r)) << screen.width() << "x" << screen.height();
        EXPECT_GE(r.width(), screen.width() * 0.9);
        EXPECT_GE(r.height(), screen.height() * 0.9);
        EXPECT_LE(std::abs(r.center().x() - screen.center().x()), 1);
    }
}

TEST_F(Layout, testRunsOnTheScreenSizeItWasStartedFor)
{
    const QByteArray expected = qgetenv("PHONG_EXPECT_SCREEN");
    if (expected.isEmpty())
        GTEST_SKIP() << "no PHONG_EXPECT_SCREEN";
    const QSize screen = QGuiApplication::primaryScreen()->size();
    EXPECT_EQ(QStringLiteral("%1x%2").arg(screen.width()).arg(screen.height()).toLatin1(), expected);
}

TEST_F(Layout, defaultWindowFitsTheScreenAndTheViewportHasHalfTheWidth)
{
    ui::MainWindow window;
    showAsTheEditorDoes(window);
    const QRect screen = available();
    std::printf("screen %dx%d: window %dx%d, viewport %dx%d\n", screen.width(), screen.height(),
                window.width(), window.height(), window.viewport()->width(), window.viewport()->height());
    EXPECT_TRUE(screen.contains(window.frameGeometry())) << window.width() << "x" << window.height();
    EXPECT_GE(window.height(), screen.height() * 0.85);  // uses the screen, not 60 % of it
    EXPECT_GE(window.viewport()->width(), window.width() / 2);
    EXPECT_GE(window.viewport()->height(), window.height() / 2);
    EXPECT_TRUE(screen.contains(globalRect(window.statusBar())));
    const QSize minimum = window.minimumSizeHint();
    EXPECT_LE(minimum.width(), screen.width());
    EXPECT_LE(minimum.height(), screen.height());
}

TEST_F(Layout, accuracyDockLeavesTheStatusBarOnScreen)
{
    ui::MainWindow window;
    showAsTheEditorDoes(window);
    auto *accuracy = window.findChild<QDockWidget *>(QStringLiteral("accuracyDock"));
    ASSERT_NE(accuracy, nullptr);
    accuracy->toggleViewAction()->trigger();
    settle();
    ASSERT_TRUE(accuracy->isVisible());
    const QRect screen = available();
    EXPECT_TRUE(screen.contains(window.frameGeometry())) << window.width() << "x" << window.height();
    EXPECT_LE(window.minimumSizeHint().height(), screen.height());
    EXPECT_TRUE(screen.contains(globalRect(window.statusBar())));
    EXPECT_GE(window.viewport()->width(), window.width() / 2);
    // Every dock, however long its panel, stays within the screen too.
    for (QDockWidget *d : window.findChildren<QDockWidget *>()) {
        if (d->isVisible() && !d->isFloating()) {
            EXPECT_LE(d->minimumSizeHint().height(), screen.height() / 2) << d->objectName().toStdString();
        }
    }
}

TEST_F(Layout, layoutIsRememberedAndResetLayoutRestoresTheDefault)
{
    int defaultLightsWidth = 0;
    {
        ui::MainWindow window;
        showAsTheEditorDoes(window);
        auto *lights = window.findChild<QDockWidget *>(QStringLiteral("lightsDock"));
        ASSERT_NE(lights, nullptr);
        defaultLightsWidth = lights->width();
        window.removeDockWidget(lights);
        window.addDockWidget(Qt::LeftDockWidgetArea, lights);  // the user moves Lights to the left
        lights->show();
        settle();
        ASSERT_EQ(window.dockWidgetArea(lights), Qt::LeftDockWidgetArea);
        window.close();  // saves the layout
    }
    {
        ui::MainWindow window;
        showAsTheEditorDoes(window);
        auto *lights = window.findChild<QDockWidget *>(QStringLiteral("lightsDock"));
        EXPECT_EQ(window.dockWidgetArea(lights), Qt::LeftDockWidgetArea);  // remembered
        QAction *reset = window.windowLayout()->resetAction();
        ASSERT_NE(reset, nullptr);
        EXPECT_FALSE(reset->text().isEmpty());
        reset->trigger();
        settle();
        EXPECT_EQ(window.dockWidgetArea(lights), Qt::RightDockWidgetArea);
        EXPECT_TRUE(lights->isVisible());
        EXPECT_NEAR(lights->width(), defaultLightsWidth, 8);
        const QRect screen = available();
        EXPECT_TRUE(screen.contains(window.frameGeometry()));
        EXPECT_GE(window.viewport()->width(), window.width() / 2);
        window.close();
    }
}

TEST_F(Layout, everyDockScrollsThroughOneScrollAreaThatAsksForLittleHeight)
{
    ui::MainWindow window;
    window.resize(window.sizeHint());
    window.show();
    settle();
    const QScrollArea *first = nullptr;
    int docks = 0;
    for (QDockWidget *d : window.findChildren<QDockWidget *>()) {
        const auto *scroll = qobject_cast<const QScrollArea *>(d->widget());
        if (d->objectName() == QLatin1String("globalDock")) {
            // The one exception: a picture stretches with its dock instead of scrolling.
            EXPECT_EQ(scroll, nullptr);
            continue;
        }
        ASSERT_NE(scroll, nullptr) << d->objectName().toStdString();
        ++docks;
        if (!first)
            first = scroll;
        // One class for every dock, EditorPanels' (Objects, Lights, Scene) and the others.
        EXPECT_EQ(typeid(*scroll), typeid(*first)) << d->objectName().toStdString();
        EXPECT_LE(scroll->sizeHint().height(), ui::WindowLayout::kDockHintHeight)
            << d->objectName().toStdString();
    }
    EXPECT_GE(docks, 7);  // and the Global dock
    // What the limit is for: at the window's size hint the viewport has phong-render's size.
    EXPECT_EQ(window.viewport()->size(), QSize(800, 600));
}

TEST_F(Layout, noDockIsCutOffOrScrollsSidewaysAtTheDefaultLayout)
{
    ui::MainWindow window;
    showAsTheEditorDoes(window);
    int docks = 0;
    for (QDockWidget *d : window.findChildren<QDockWidget *>()) {
        if (d->isFloating() || d->isHidden())
            continue;  // the Global view starts floating (a window of its own), Accuracy hidden
        const auto *scroll = qobject_cast<const QScrollArea *>(d->widget());
        ASSERT_NE(scroll, nullptr) << d->objectName().toStdString();
        ++docks;
        const int needed = scroll->widget()->minimumSizeHint().width();
        const int shown = scroll->viewport()->width();
        std::printf("%-16s needs %4d px, has %4d px\n", qPrintable(d->objectName()), needed, shown);
        EXPECT_LE(needed, shown) << d->objectName().toStdString() << " is cut off at the side";
        EXPECT_EQ(scroll->horizontalScrollBarPolicy(), Qt::ScrollBarAlwaysOff)
            << d->objectName().toStdString();
    }
    EXPECT_GE(docks, 6);
    EXPECT_GE(window.viewport()->width(), window.width() / 2);  // still half the width
}

// Text a box cannot show is as lost as a dock cut off at the side: every combo box, spin box
// and line edit of every dock (each dock raised in turn) shows its whole text, the combo boxes
// their short names (BriefComboBox) with the full entry in the list and the tooltip.
TEST_F(Layout, everyBoxInEveryDockShowsItsWholeTextAtTheDefaultLayout)
{
    ui::MainWindow window;
    showAsTheEditorDoes(window);
    int checked = 0;
    for (QDockWidget *d : window.findChildren<QDockWidget *>()) {
        if (d->isFloating() || d->isHidden())
            continue;
        d->raise();
        settle(100);
        const std::string dock = d->objectName().toStdString();
        for (QComboBox *box : d->findChildren<QComboBox *>()) {
            if (!box->isVisible())
                continue;
            const auto *brief = qobject_cast<ui::BriefComboBox *>(box);
            const QString text = brief ? brief->briefText() : box->currentText();
            QStyleOptionComboBox opt;
            opt.initFrom(box);
            opt.editable = box->isEditable();
            const int room =
                box->style()->subControlRect(QStyle::CC_ComboBox, &opt, QStyle::SC_ComboBoxEditField, box).width();
            EXPECT_LE(box->fontMetrics().horizontalAdvance(text), room)
                << dock << ": combo box shows \"" << text.toStdString() << "\" cut off";
            if (brief) {  // the full entry is one hover away
                EXPECT_TRUE(box->toolTip().contains(box->currentText())) << box->toolTip().toStdString();
            }
            ++checked;
        }
        for (QLineEdit *line : d->findChildren<QLineEdit *>()) {
            if (!line->isVisible() || qobject_cast<QComboBox *>(line->parentWidget()))
                continue;
            const QMargins m = line->textMargins();
            const int room = line->contentsRect().width() - m.left() - m.right() - 4;  // QLineEdit's 2 px a side
            EXPECT_LE(line->fontMetrics().horizontalAdvance(line->text()), room)
                << dock << ": " << line->parentWidget()->objectName().toStdString() << " shows \""
                << line->text().toStdString() << "\" cut off";
            ++checked;
        }
    }
    EXPECT_GE(checked, 20);
}

TEST_F(Layout, resetLayoutIsInTheViewMenu)
{
    ui::MainWindow window;
    QMenu *view = window.menuBar()->findChild<QMenu *>(QStringLiteral("viewMenu"));
    ASSERT_NE(view, nullptr);
    EXPECT_TRUE(view->actions().contains(window.windowLayout()->resetAction()));
}

}  // namespace

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();  // test discovery needs no display
    QTemporaryDir config;        // the layout lives in QSettings: keep the tests' away from the user's
    qputenv("XDG_CONFIG_HOME", config.path().toLocal8Bit());
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    QApplication app(argc, argv);
    return RUN_ALL_TESTS();
}
