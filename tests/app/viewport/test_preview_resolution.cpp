// The automatic preview resolution's rule (ViewportWidget::nextAutoRenderScale), without GL: a
// frame over the budget steps down one level, one well under it steps up, and on a frame time
// that grows with the drawn area the scale settles on a level and stays there.
#include <QtTest/QtTest>

#include <cmath>
#include <iterator>

#include "viewport_widget.h"

using pyro::app::ViewportWidget;

namespace {
constexpr double kBudget = ViewportWidget::kFrameBudgetMs;
const double* const kLevels = ViewportWidget::kRenderScaleLevels;
constexpr std::size_t kLevelCount = std::size(ViewportWidget::kRenderScaleLevels);

double next(double scale, double ms) { return ViewportWidget::nextAutoRenderScale(scale, ms); }
}  // namespace

class PreviewResolutionTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theLevelsRunFromFullResolutionDownToTheMinimum() {
        QCOMPARE(kLevels[0], 1.0);
        QCOMPARE(kLevels[kLevelCount - 1], ViewportWidget::kMinRenderScale);
        for (std::size_t i = 1; i < kLevelCount; ++i) QVERIFY(kLevels[i] < kLevels[i - 1]);
    }

    void aFrameOverTheBudgetStepsDownOneLevel() {
        for (std::size_t i = 0; i + 1 < kLevelCount; ++i) QCOMPARE(next(kLevels[i], 2.0 * kBudget), kLevels[i + 1]);
        QCOMPARE(next(kLevels[kLevelCount - 1], 10.0 * kBudget), ViewportWidget::kMinRenderScale);  // the floor
    }

    void aFrameThatWouldStayUnderTheBudgetWithMorePixelsStepsUp() {
        for (std::size_t i = 1; i < kLevelCount; ++i) {
            const double area = (kLevels[i - 1] * kLevels[i - 1]) / (kLevels[i] * kLevels[i]);
            // Grown by the area ratio: just under 0.8 of the budget steps up, just over stays.
            QCOMPARE(next(kLevels[i], 0.79 * kBudget / area), kLevels[i - 1]);
            QCOMPARE(next(kLevels[i], 0.81 * kBudget / area), kLevels[i]);
        }
        QCOMPARE(next(1.0, 1.0), 1.0);  // nothing above full resolution
    }

    void aFrameWithinTheBudgetKeepsItsLevel() {
        QCOMPARE(next(1.0, kBudget), 1.0);
        QCOMPARE(next(0.5, 0.9 * kBudget), 0.5);
    }

    void aMissingMeasurementChangesNothing() {
        QCOMPARE(next(0.5, std::nan("")), 0.5);
        QCOMPARE(next(0.5, -1.0), 0.5);  // a GL time that is not known yet
    }

    void aScaleBetweenLevelsMovesFromTheLevelBelowIt() {
        QCOMPARE(next(0.6, 2.0 * kBudget), 0.35);  // 0.6 counts as 0.5, one level down is 0.35
        QCOMPARE(next(0.6, 0.5 * kBudget), 0.5);
    }

    // Frame time = fixed + per-area * scale^2 (vertices, then fragments): from full resolution
    // the scale falls to the largest level within the budget (or the floor) and then never moves.
    void onAFrameTimeThatGrowsWithTheAreaTheScaleSettlesAndStays() {
        struct Model {
            double fixedMs, areaMs;
        };
        for (const Model m : {Model{5, 20}, Model{5, 200}, Model{10, 600}, Model{30, 900}, Model{60, 100}}) {
            auto frameMs = [&](double s) { return m.fixedMs + m.areaMs * s * s; };
            double expected = kLevels[kLevelCount - 1];
            for (std::size_t i = 0; i < kLevelCount; ++i)
                if (frameMs(kLevels[i]) <= kBudget) {
                    expected = kLevels[i];
                    break;
                }
            double s = 1.0;
            for (int frame = 0; frame < 20; ++frame) s = next(s, frameMs(s));
            QVERIFY2(s == expected, qPrintable(QStringLiteral("fixed %1 ms, area %2 ms: settled at %3, want %4")
                                                   .arg(m.fixedMs).arg(m.areaMs).arg(s).arg(expected)));
            for (int frame = 0; frame < 20; ++frame) QCOMPARE(next(s, frameMs(s)), s);
        }
    }
};

QTEST_APPLESS_MAIN(PreviewResolutionTest)
#include "test_preview_resolution.moc"
