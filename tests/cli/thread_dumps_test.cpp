// "1-thread and 2-thread dumps are identical": the simulation is deterministic at any thread
// count, so the final state dumps of a 1-thread and a 2-thread run are the same bytes.
#include <QtTest>

#include "cli_run.h"

using namespace clitest;
namespace fs = std::filesystem;

class ThreadDumps : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void oneAndTwoThreadDumpsAreIdentical_data() {
        QTest::addColumn<QString>("preset");
        QTest::addColumn<int>("frames");
        // Enough frames for the tracer counts to pass the parallel chunk size (2048 particles),
        // so two threads really split the work.
        QTest::newRow("campfire") << "campfire.json" << 30;
        QTest::newRow("seed-ball") << "seed-ball.json" << 30;
    }
    void oneAndTwoThreadDumpsAreIdentical() {
        QFETCH(QString, preset);
        QFETCH(int, frames);
        const fs::path file = sourceDir() / "presets" / preset.toStdString();
        if (!fs::exists(file)) QFAIL(("missing " + file.string()).c_str());
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path d = tmp.path().toStdString();
        std::string dumps[2];
        for (int t = 1; t <= 2; ++t) {
            const fs::path out = d / ("dump" + std::to_string(t) + ".json");
            const Run r = runCli({"simulate", q(file), "--frames", QString::number(frames), "--threads",
                                  QString::number(t), "--dump", q(out)});
            QVERIFY2(r.ok(), r.describe().c_str());
            dumps[t - 1] = readAll(out);
        }
        QVERIFY2(dumps[0].find("\"p\":[") != std::string::npos, "the dump holds no particle");
        QVERIFY2(dumps[0].size() > 1000, "the dump is nearly empty");
        if (dumps[0] != dumps[1]) {
            std::size_t i = 0;
            while (i < dumps[0].size() && i < dumps[1].size() && dumps[0][i] == dumps[1][i]) ++i;
            const std::size_t from = i > 200 ? i - 200 : 0;
            QFAIL(("dumps differ at byte " + std::to_string(i) + ":\n1 thread:  " + dumps[0].substr(from, 300) +
                   "\n2 threads: " + dumps[1].substr(from, 300))
                      .c_str());
        }
    }

    void theSameRunTwiceGivesTheSameStatistics() {
        // Everything in the stats except wall time is simulation data and repeats exactly.
        const fs::path file = sourceDir() / "presets" / "campfire.json";
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        std::string stats[2];
        for (int i = 0; i < 2; ++i) {
            const fs::path out = fs::path(tmp.path().toStdString()) / ("stats" + std::to_string(i) + ".json");
            const Run r = runCli({"simulate", q(file), "--frames", "20", "--threads", QString::number(i + 1),
                                  "--stats-json", q(out)});
            QVERIFY2(r.ok(), r.describe().c_str());
            QFile f(q(out));
            QVERIFY(f.open(QIODevice::ReadOnly));
            const QJsonArray frames = QJsonDocument::fromJson(f.readAll()).object().value("frames").toArray();
            QCOMPARE(frames.size(), 20);
            std::string s;
            for (const auto& fr : frames) {
                QJsonObject o = fr.toObject();
                QVERIFY(o.contains("ms"));
                o.remove("ms");
                s += QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString();
            }
            stats[i] = s;
        }
        QCOMPARE(stats[0], stats[1]);
    }
};

QTEST_GUILESS_MAIN(ThreadDumps)
#include "thread_dumps_test.moc"
