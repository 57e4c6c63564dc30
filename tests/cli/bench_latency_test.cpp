// "bench --latency measures a round trip between two CPUs, or says why it cannot": the
// core-to-core round trip that bench.sh puts beside the thread speed-ups. With two CPUs the
// JSON names two distinct CPUs and a positive, finite time; on one CPU it reports none instead
// of spinning two threads on one core. The parallel loop's cost is reported either way. No
// timing is asserted.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <cmath>

#include "cli_run.h"

using namespace clitest;
namespace fs = std::filesystem;

class BenchLatency : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void aRoundTripIsReportedBetweenTwoCpusOrNotAtAll() {
        const Run r = runCli({"bench", "--latency", "--repeat", "1", "--json"});
        QVERIFY2(r.ok(), r.describe().c_str());
        const QJsonObject lat = QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object().value("latency").toObject();
        QVERIFY2(!lat.isEmpty(), r.describe().c_str());
        QCOMPARE(lat.value("repeats").toInt(), 1);
        // The parallel loop's timing is there whatever the CPU count.
        const QJsonObject fj = lat.value("fork_join").toObject();
        QVERIFY2(fj.value("threads").toInt() >= 1, r.describe().c_str());
        QVERIFY(fj.value("work_us").toDouble() > 0.0 && fj.value("loop_us").toDouble() > 0.0);
        const QJsonValue trip = lat.value("round_trip_ns");
        const QJsonArray cpus = lat.value("cpus").toArray();
        if (trip.isNull()) {
            QVERIFY2(cpus.isEmpty(), "no round trip, yet CPUs are named");
            return;
        }
        QVERIFY(std::isfinite(trip.toDouble()) && trip.toDouble() > 0.0);
        QVERIFY(lat.value("best_round_trip_ns").toDouble() <= trip.toDouble());
        QCOMPARE(cpus.size(), 2);
        QVERIFY2(cpus[0].toInt() != cpus[1].toInt(), "both threads on one CPU");
    }

    void latencyWithASceneIsRefused() {
        const fs::path file = sourceDir() / "presets" / "campfire.json";
        const Run r = runCli({"bench", q(file), "--latency", "--frames", "1"});
        QVERIFY2(r.finished && !r.crashed, r.describe().c_str());
        QVERIFY2(r.exitCode != 0, r.describe().c_str());
        QVERIFY2(r.err.find("--latency") != std::string::npos, r.describe().c_str());
    }
};

QTEST_GUILESS_MAIN(BenchLatency)
#include "bench_latency_test.moc"
