// "the runtime export simulates to a dump identical to the preset's own": for every shipped
// preset, simulating its runtime export gives the same final state, byte for byte.
#include <QtTest>

#include "cli_run.h"

using namespace clitest;
namespace fs = std::filesystem;

class RuntimeDump : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theRuntimeExportSimulatesToADumpIdenticalToThePresetsOwn_data() {
        QTest::addColumn<QString>("preset");
        for (const auto& p : shippedPresets()) QTest::newRow(p.filename().string().c_str()) << q(p);
    }
    void theRuntimeExportSimulatesToADumpIdenticalToThePresetsOwn() {
        QFETCH(QString, preset);
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path d = tmp.path().toStdString();
        const fs::path runtime = d / "runtime.json", a = d / "preset-dump.json", b = d / "runtime-dump.json";
        Run r = runCli({"export", preset, "--out", q(runtime)});
        QVERIFY2(r.ok(), r.describe().c_str());
        QVERIFY2(readAll(runtime).find("pyrograph-runtime") != std::string::npos, "the export does not say its format");
        r = runCli({"simulate", preset, "--frames", "20", "--dump", q(a)});
        QVERIFY2(r.ok(), r.describe().c_str());
        r = runCli({"simulate", q(runtime), "--frames", "20", "--dump", q(b)});
        QVERIFY2(r.ok(), r.describe().c_str());
        const std::string da = readAll(a), db = readAll(b);
        QVERIFY2(da.find("\"vortons\":[") != std::string::npos, "not a dump");
        QVERIFY2(da == db, "the runtime export's dump differs from the preset's");
    }

    void exportingTheExportAgainChangesNothing() {
        const fs::path campfire = sourceDir() / "presets" / "campfire.json";
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        const fs::path d = tmp.path().toStdString();
        Run r = runCli({"export", q(campfire), "--out", q(d / "once.json")});
        QVERIFY2(r.ok(), r.describe().c_str());
        r = runCli({"export", q(d / "once.json"), "--out", q(d / "twice.json")});
        QVERIFY2(r.ok(), r.describe().c_str());
        QVERIFY(readAll(d / "once.json") == readAll(d / "twice.json"));
    }
};

QTEST_GUILESS_MAIN(RuntimeDump)
#include "runtime_dump_test.moc"
