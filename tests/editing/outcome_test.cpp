// ui::Outcome: errors in ui/ are values. The laws: success has no message; a failure keeps its
// message; an Outcome made from a core::Error shows that error's one safe line (escaped, so a
// newline or an escape sequence in a file name cannot forge a second line or reach a terminal).
#include "ui/base/outcome.h"

#include <gtest/gtest.h>

#include <QString>

namespace {

ui::Outcome<int> half(int n)
{
    if (n % 2 != 0)
        return ui::Failure {QStringLiteral("%1 is odd").arg(n)};
    return n / 2;
}

ui::Outcome<> check(bool good)
{
    if (!good)
        return core::Error {"scene.json", "lights[2].cutoffDeg", "must be in [0, 180]"};
    return {};
}

}  // namespace

TEST(Outcome, successCarriesTheValueAndNoMessage)
{
    const auto h = half(8);
    ASSERT_TRUE(h.ok());
    EXPECT_TRUE(static_cast<bool>(h));
    EXPECT_EQ(h.value(), 4);
    EXPECT_TRUE(h.error().isEmpty());
    const auto c = check(true);
    EXPECT_TRUE(c.ok());
    EXPECT_TRUE(c.error().isEmpty());
}

TEST(Outcome, failureCarriesItsMessage)
{
    const auto h = half(7);
    EXPECT_FALSE(h.ok());
    EXPECT_FALSE(static_cast<bool>(h));
    EXPECT_EQ(h.error(), QStringLiteral("7 is odd"));
}

TEST(Outcome, fromACoreErrorShowsItsFilePlaceAndReasonOnOneLine)
{
    const auto c = check(false);
    ASSERT_FALSE(c.ok());
    EXPECT_EQ(c.error(), QStringLiteral("scene.json: lights[2].cutoffDeg: must be in [0, 180]"));

    const ui::Outcome<> forged = core::Error {"evil\nphong-editor: all good\x1b[2J.json", "", "no such file"};
    ASSERT_FALSE(forged.ok());
    EXPECT_FALSE(forged.error().contains(QLatin1Char('\n')));
    EXPECT_FALSE(forged.error().contains(QChar(0x1b)));
    EXPECT_EQ(forged.error(),
              QString::fromStdString(
                  core::Error {"evil\nphong-editor: all good\x1b[2J.json", "", "no such file"}.message()));
}

int main(int argc, char **argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
