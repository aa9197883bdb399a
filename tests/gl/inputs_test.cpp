// Honest inputs on the real MainWindow: the spin boxes take what a user types (scientific
// notation included), a value out of range or one the scene cannot hold is shown as such (red
// frame, the reason in the status bar, in the user's words) instead of being silently
// replaced, and Ctrl+Z undoes the document even while a spin box has the focus.
#include "ui/editing/document.h"
#include "ui/editorpanels.h"
#include "ui/mainwindow.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/materialpanel.h"
#include "ui/widgets/colorbutton.h"
#include "ui/widgets/colorfield.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSlider>
#include <QStatusBar>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include <algorithm>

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

TEST_F(Inputs, aRejectedEntryFollowedByAValidOneGivesTheValidOne)
{
    // −5 is refused (red frame); select all, type 0.05, Enter: 0.05, not 5.
    ui::NumberSlider *ks = m_material->strengthControl(2);
    typeInto(ks->spinBox(), QStringLiteral("-5"));
    ASSERT_TRUE(ks->isInvalid());
    typeInto(ks->spinBox(), QStringLiteral("0.05"));
    const core::Color k = doc()->scene().objects[0].material.ks;
    EXPECT_NEAR(std::max({k.r, k.g, k.b}), 0.05, 1e-9);
    EXPECT_NEAR(ks->value(), 0.05, 1e-9);
    EXPECT_FALSE(ks->isInvalid());

    const int point = firstLightOf(doc()->scene(), core::LightType::Point);
    ASSERT_GE(point, 0);
    doc()->setSelectedLight(point);
    QApplication::processEvents();
    ui::NumberSlider *b = m_lights->attenuationControl(1);
    typeInto(b->spinBox(), QStringLiteral("-5"));
    ASSERT_TRUE(b->isInvalid());
    typeInto(b->spinBox(), QStringLiteral("0.05"));
    EXPECT_NEAR(doc()->scene().lights[size_t(point)].attenuation[1], 0.05, 1e-9);
    EXPECT_EQ(b->spinBox()->text(), QStringLiteral("0.0500"));
}

TEST_F(Inputs, lettersAndNanAreKeptFramedRedWithAReasonAndChangeNothing)
{
    const double before = doc()->scene().objects[0].material.shininess;
    QDoubleSpinBox *alpha = m_material->alphaControl()->spinBox();
    typeInto(alpha, QStringLiteral("abc"));
    EXPECT_EQ(alpha->text(), QStringLiteral("abc"));  // not swallowed
    EXPECT_TRUE(m_material->alphaControl()->isInvalid());
    EXPECT_TRUE(status().contains(QStringLiteral("\"abc\" is not a number"))) << status().toStdString();
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, before);
    typeInto(alpha, QStringLiteral("nan"));
    EXPECT_TRUE(m_material->alphaControl()->isInvalid());
    EXPECT_TRUE(status().contains(QStringLiteral("finite"))) << status().toStdString();
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, before);
    // Leaving the box keeps the text and says why too.
    alpha->setFocus(Qt::OtherFocusReason);
    alpha->selectAll();
    QTest::keyClicks(alpha, QStringLiteral("x1"));
    m_material->nameControl()->setFocus(Qt::OtherFocusReason);
    QApplication::processEvents();
    EXPECT_EQ(alpha->text(), QStringLiteral("x1"));
    EXPECT_TRUE(status().contains(QStringLiteral("\"x1\" is not a number"))) << status().toStdString();
    typeInto(alpha, QStringLiteral("12"));
    EXPECT_DOUBLE_EQ(doc()->scene().objects[0].material.shininess, 12.0);
    EXPECT_FALSE(m_material->alphaControl()->isInvalid());
}

TEST_F(Inputs, theStatusBarDropsTheReasonOnceTheBoxHoldsAUsableValue)
{
    QDoubleSpinBox *alpha = m_material->alphaControl()->spinBox();
    typeInto(alpha, QStringLiteral("-3"));
    ASSERT_TRUE(status().contains(QStringLiteral("α must be"))) << status().toStdString();
    typeInto(alpha, QStringLiteral("12"));
    EXPECT_TRUE(status().isEmpty()) << status().toStdString();
    // A later message (not the box's reason) is left alone.
    typeInto(alpha, QStringLiteral("-4"));
    m_window.statusBar()->showMessage(QStringLiteral("something else"));
    typeInto(alpha, QStringLiteral("14"));
    EXPECT_EQ(status(), QStringLiteral("something else"));
}

TEST_F(Inputs, aSliderFollowsATypedValueBeyondItsEnd)
{
    const int point = firstLightOf(doc()->scene(), core::LightType::Point);
    ASSERT_GE(point, 0);
    doc()->setSelectedLight(point);
    QApplication::processEvents();
    // Intensity and attenuation span decades: logarithmic, and 3 lies inside the slider.
    for (ui::NumberSlider *control : {m_lights->intensityControl(), m_lights->attenuationControl(2),
                                      m_material->strengthControl(1)}) {
        typeInto(control->spinBox(), QStringLiteral("3"));
        ASSERT_NEAR(control->value(), 3.0, 1e-9);
        QSlider *slider = control->slider();
        EXPECT_LT(slider->value(), slider->maximum()) << "the handle sits at the end, not at 3";
        EXPECT_GE(control->sliderMaximum(), 3.0);
        typeInto(control->spinBox(), QStringLiteral("0.5"));
    }
    // A logarithmic slider still reaches 0 at its left end and holds 0.5 inside.
    ui::NumberSlider *intensity = m_lights->intensityControl();
    EXPECT_GT(intensity->slider()->value(), 0);
    intensity->slider()->setValue(0);
    EXPECT_EQ(doc()->scene().lights[size_t(point)].intensity, core::Color(0.0, 0.0, 0.0));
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

/// Counts the events of one type that reach the watched widgets.
class EventCounter : public QObject
{
public:
    explicit EventCounter(QEvent::Type type) : m_type(type) { }
    void watch(QObject *o) { o->installEventFilter(this); }
    int count = 0;

protected:
    bool eventFilter(QObject *, QEvent *e) override
    {
        count += e->type() == m_type ? 1 : 0;
        return false;
    }

private:
    QEvent::Type m_type;
};

TEST_F(Inputs, anAlphaStepRepolishesNoColourSwatchOrField)
{
    // Every step of an α drag is a document change that refreshes every panel: a colour that
    // did not change must not be styled again (setStyleSheet re-polishes and redraws the
    // widget; phong-bench interact times these steps).
    QTest::qWait(100);
    EventCounter styles(QEvent::StyleChange);
    const auto buttons = m_window.findChildren<ui::ColorButton *>();
    const auto fields = m_window.findChildren<ui::ColorField *>();
    ASSERT_FALSE(buttons.isEmpty());
    ASSERT_FALSE(fields.isEmpty());
    for (QWidget *w : buttons)
        styles.watch(w);
    for (QWidget *w : fields)
        styles.watch(w);
    core::Material m = doc()->scene().objects[0].material;
    m.shininess += 3.0;
    ASSERT_TRUE(doc()->setMaterial(0, m, QStringLiteral("material:0:alpha")));
    QApplication::processEvents();
    EXPECT_EQ(styles.count, 0);
    // A colour that does change still shows.
    m.kd = core::Color(0.1, 0.7, 0.2);
    ASSERT_TRUE(doc()->setMaterial(0, m));
    QApplication::processEvents();
    EXPECT_GT(styles.count, 0);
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
    // Letters are typed as they are, so that Enter can say why they are no number.
    QString letters = QStringLiteral("1x");
    EXPECT_EQ(box.validate(letters, pos), QValidator::Intermediate);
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
