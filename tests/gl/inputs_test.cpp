// Honest inputs on the real MainWindow: the spin boxes take what a user types (scientific
// notation included), a value out of range or one the scene cannot hold is shown as such (red
// frame, the reason in the status bar, in the user's words) instead of being silently
// replaced, and Ctrl+Z undoes the document even while a spin box has the focus.
#include "ui/editing/document.h"
#include "ui/editorpanels.h"
#include "ui/mainwindow.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/materialpanel.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

namespace {

// Types `text` into the spin box as a user does: focus, select all, type, Enter.
void typeInto(QDoubleSpinBox *spin, const QString &text)
{
    spin->setFocus(Qt::OtherFocusReason);
    spin->selectAll();
    QTest::keyClicks(spin, text);
    QTest::keyClick(spin, Qt::Key_Return);
    QApplication::processEvents();
}

int firstLightOf(const core::Scene &scene, core::LightType type)
{
    for (size_t i = 0; i < scene.lights.size(); ++i)
        if (scene.lights[i].type == type)
            return int(i);
    return -1;
}

class Inputs : public ::testing::Test
{
protected:
    void SetUp() override
    {
        m_window.show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(&m_window));
        m_window.activateWindow();
        QApplication::setActiveWindow(&m_window);
        m_material = m_window.findChild<ui::MaterialPanel *>();
        m_lights = m_window.findChild<ui::LightsPanel *>();
        ASSERT_NE(m_material, nullptr);
        ASSERT_NE(m_lights, nullptr);
    }
    ui::Document *doc() { return m_window.document(); }
    QString status() { return m_window.statusBar()->currentMessage(); }

    ui::MainWindow m_window;
    ui::MaterialPanel *m_material = nullptr;
    ui::LightsPanel *m_lights = nullptr;
};

TEST_F(Inputs, alphaSpinBoxTakesScientificNotation)
{
    QDoubleSpinBox *alpha = m_material->alphaControl()->spinBox();
    typeInto(alpha, QStringLiteral("1e6"));
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 1e6);
    typeInto(alpha, QStringLiteral("2.5E1"));
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 25.0);
    EXPECT_FALSE(m_material->alphaControl()->isInvalid());
}

TEST_F(Inputs, outOfRangeValueStaysShownFramedRedWithTheReasonAndChangesNothing)
{
    const double before = doc()->scene().objects[0].material.shininess;
    QDoubleSpinBox *alpha = m_material->alphaControl()->spinBox();
    typeInto(alpha, QStringLiteral("-3"));
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, before);  // not applied
    EXPECT_TRUE(m_material->alphaControl()->isInvalid());
    EXPECT_TRUE(alpha->property("invalidInput").toBool());
    EXPECT_TRUE(alpha->styleSheet().contains(QStringLiteral("border")));
    EXPECT_EQ(alpha->text(), QStringLiteral("-3.000"));  // as typed, not replaced
    EXPECT_TRUE(status().contains(QStringLiteral("α must be between 0 and"))) << status().toStdString();
    // A valid value clears the frame.
    typeInto(alpha, QStringLiteral("12"));
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 12.0);
    EXPECT_FALSE(m_material->alphaControl()->isInvalid());
}

TEST_F(Inputs, allZeroAttenuationIsRefusedAndSaidInTheUsersWords)
{
    const int point = firstLightOf(doc()->scene(), core::LightType::Point);
    ASSERT_GE(point, 0);
    doc()->setSelectedLight(point);
    QApplication::processEvents();
    core::Light light = doc()->scene().lights[size_t(point)];
    light.attenuation = {1.0, 0.0, 0.0};
    ASSERT_TRUE(doc()->setLight(point, light) || doc()->scene().lights[size_t(point)] == light);
    QApplication::processEvents();
    QDoubleSpinBox *a = m_lights->attenuationControl(0)->spinBox();
    typeInto(a, QStringLiteral("0"));
    EXPECT_EQ(doc()->scene().lights[size_t(point)].attenuation, glm::dvec3(1.0, 0.0, 0.0));  // refused
    EXPECT_TRUE(m_lights->attenuationControl(0)->isInvalid());
    EXPECT_EQ(a->text(), QStringLiteral("0.0000"));  // still shows what the user typed
    const QString said = status();
    EXPECT_TRUE(said.contains(QStringLiteral("attenuation"))) << said.toStdString();
    EXPECT_FALSE(said.contains(QStringLiteral("lights["))) << said.toStdString();
    EXPECT_TRUE(said.contains(QStringLiteral("light \""))) << said.toStdString();
}

TEST_F(Inputs, ctrlZInASpinBoxUndoesTheDocument)
{
    const double before = doc()->scene().objects[0].material.shininess;
    QDoubleSpinBox *alpha = m_material->alphaControl()->spinBox();
    typeInto(alpha, QStringLiteral("77"));
    ASSERT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 77.0);
    ASSERT_TRUE(alpha->hasFocus());
    QTest::keyClick(alpha, Qt::Key_Z, Qt::ControlModifier);
    QApplication::processEvents();
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, before);
    EXPECT_NEAR(alpha->value(), before, 1e-3);  // the spin box shows the undone value
    QTest::keyClick(alpha, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QApplication::processEvents();
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 77.0);
}

TEST(NumberSpinBoxParse, acceptsCommonNotations)
{
    bool ok = false;
    EXPECT_DOUBLE_EQ(ui::NumberSpinBox::parse(QStringLiteral("1e6"), &ok), 1e6);
    EXPECT_TRUE(ok);
    EXPECT_DOUBLE_EQ(ui::NumberSpinBox::parse(QStringLiteral(" -2.5E-3 "), &ok), -2.5e-3);
    EXPECT_TRUE(ok);
    ui::NumberSpinBox::parse(QStringLiteral("abc"), &ok);
    EXPECT_FALSE(ok);
    ui::NumberSpinBox::parse(QStringLiteral("inf"), &ok);
    EXPECT_FALSE(ok);
    ui::NumberSpinBox box;
    int pos = 0;
    QString partial = QStringLiteral("1e");
    EXPECT_EQ(box.validate(partial, pos), QValidator::Intermediate);
    QString letters = QStringLiteral("1x");
    EXPECT_EQ(box.validate(letters, pos), QValidator::Invalid);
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
