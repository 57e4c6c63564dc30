// "Copies of a bench scene run the same simulation": bench --copies K runs K identical
// simulations at once, one thread each, to measure what K threads could give at most. Each copy
// must simulate exactly what one run does (the simulation is deterministic), or the ceiling
// would compare different work. No timing is asserted.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include "cli_run.h"

using namespace clitest;
namespace fs = std::filesystem;

class BenchCopies : public QObject {
    Q_OBJECT
    static QJsonObject bench(const QStringList& extra) {
        const fs::path file = sourceDir() / "presets" / "campfire.json";
        QStringList args = {"bench", q(file), "--vortons", "300", "--tracers", "3000", "--frames", "4", "--warmup", "2",
                            "--json"};
        args += extra;
        const Run r = runCli(args);
        if (!r.ok()) qWarning("%s", r.describe().c_str());
        return r.ok() ? QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object() : QJsonObject{};
    }
private Q_SLOTS:
    void copiesRunTheSameSimulationAsOneRun() {
        const QJsonObject one = bench({"--threads", "1"});
        const QJsonObject two = bench({"--copies", "2"});
        QVERIFY(!one.isEmpty() && !two.isEmpty());
        QCOMPARE(two.value("copies").toInt(), 2);
        QCOMPARE(two.value("threads").toInt(), 1);
        const QJsonArray ms = two.value("copy_ms_per_step").toArray();
        const QJsonArray vortons = two.value("copy_vortons").toArray(), tracers = two.value("copy_tracers").toArray();
        QCOMPARE(ms.size(), 2);
        QCOMPARE(vortons.size(), 2);
        QCOMPARE(tracers.size(), 2);
        for (int c = 0; c < 2; ++c) {
            QVERIFY2(ms[c].toDouble() > 0.0, "a copy timed no frame");
            // The same mean particle counts as the single run, exactly: the same steps.
            QCOMPARE(vortons[c].toDouble(), one.value("vortons").toDouble());
            QCOMPARE(tracers[c].toDouble(), one.value("tracers").toDouble());
        }
        QVERIFY(one.value("vortons").toDouble() > 100.0);
    }

    void copiesWithAThreadCountAreRefused() {
        const fs::path file = sourceDir() / "presets" / "campfire.json";
        const Run r = runCli({"bench", q(file), "--copies", "2", "--threads", "2", "--frames", "1"});
        QVERIFY2(r.finished && !r.crashed, r.describe().c_str());
        QVERIFY2(r.exitCode != 0, r.describe().c_str());
        QVERIFY2(r.err.find("--copies") != std::string::npos, r.describe().c_str());
    }
};

QTEST_GUILESS_MAIN(BenchCopies)
#include "bench_copies_test.moc"
