// pyrograph-cli on every bad file: exits non-zero (no signal) with a message naming the file,
// the JSON path or node, and the problem, and never hangs: a run that does not finish within
// its limit is killed and counts as a failure (a hang), not as a timing measurement.
#include <QtTest>

#include <QProcess>

#include "corpus.h"

using namespace pyro::reliability;

namespace {

constexpr int kHangLimitMs = 120000;  // far beyond any legitimate run; reaching it means a hang

struct Run {
    bool finished = false;
    bool crashed = false;
    int exitCode = -1;
    std::string output;  // stdout + stderr
};

QString cliPath() {
#ifdef PYROGRAPH_CLI_PATH
    return QStringLiteral(PYROGRAPH_CLI_PATH);
#else
    return {};
#endif
}

Run runCli(const QStringList& args) {
    QProcess p;
    p.setProcessChannelMode(QProcess::MergedChannels);
    p.start(cliPath(), args);
    Run r;
    if (!p.waitForStarted(kHangLimitMs)) {
        r.output = "could not start " + cliPath().toStdString();
        return r;
    }
    r.finished = p.waitForFinished(kHangLimitMs);
    if (!r.finished) {
        p.kill();
        p.waitForFinished(5000);
    }
    r.crashed = p.exitStatus() == QProcess::CrashExit;
    r.exitCode = p.exitCode();
    r.output = p.readAll().toStdString();
    return r;
}

std::string describe(const Run& r) {
    return "exit " + std::to_string(r.exitCode) + (r.crashed ? " (crashed)" : "") +
           (r.finished ? "" : " (hung, killed)") + ", output: " + r.output.substr(0, 600);
}

}  // namespace

class CliTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void initTestCase() {
        if (cliPath().isEmpty() || !QFileInfo::exists(cliPath()))
            QSKIP("pyrograph-cli is not built in this configuration");
    }

    void theCliExitsNonZeroWithAMessageAndNeverCrashesOrHangs_data() {
        QTest::addColumn<QString>("command");
        QTest::addColumn<int>("index");
        const auto cases = badCases();
        for (const char* command : {"validate", "simulate"})
            for (int i = 0; i < int(cases.size()); ++i)
                QTest::newRow((std::string(command) + " " + cases[i].name).c_str()) << command << i;
    }
    void theCliExitsNonZeroWithAMessageAndNeverCrashesOrHangs() {
        QFETCH(QString, command);
        QFETCH(int, index);
        const BadCase c = badCases()[std::size_t(index)];
        if (!c.openFinding.empty()) QSKIP(("open finding: " + c.openFinding).c_str());
        if (!c.openFindingCli.empty()) QSKIP(("open CLI finding: " + c.openFindingCli).c_str());
        QStringList args{command, QString::fromStdString(c.path.string())};
        if (command == "simulate") args << "--frames" << "2";
        const Run r = runCli(args);
        QVERIFY2(r.finished, describe(r).c_str());
        QVERIFY2(!r.crashed, describe(r).c_str());
        QVERIFY2(r.exitCode != 0, describe(r).c_str());
        QVERIFY2(r.output.find(c.path.filename().string()) != std::string::npos,
                 ("the message does not name the file; " + describe(r)).c_str());
        const std::string missing = missingPart(r.output, c.expect);
        QVERIFY2(missing.empty(), (c.covers + ": " + missing + "; " + describe(r)).c_str());
    }

    void malformedCommandLinesExitNonZeroWithAMessage_data() {
        QTest::addColumn<QStringList>("args");
        QTest::newRow("no command") << QStringList{};
        QTest::newRow("unknown command") << QStringList{"explode"};
        QTest::newRow("validate without a file") << QStringList{"validate"};
        QTest::newRow("negative frames") << QStringList{"simulate", "x.json", "--frames", "-5"};
        QTest::newRow("frames not a number") << QStringList{"simulate", "x.json", "--frames", "many"};
        QTest::newRow("huge frames") << QStringList{"simulate", "x.json", "--frames", "99999999999999999999"};
        QTest::newRow("bad frame range") << QStringList{"bake", "x.json", "--frames", "9-3", "--out", "nowhere"};
        QTest::newRow("zero threads") << QStringList{"simulate", "x.json", "--frames", "1", "--threads", "-1"};
    }
    void malformedCommandLinesExitNonZeroWithAMessage() {
        QFETCH(QStringList, args);
        const Run r = runCli(args);
        QVERIFY2(r.finished && !r.crashed, describe(r).c_str());
        QVERIFY2(r.exitCode != 0, describe(r).c_str());
        QVERIFY2(!r.output.empty(), "no message");
    }

    void everyShippedPresetValidates() {
        const auto presets = presetFiles();
        if (presets.empty()) QSKIP("presets/ is empty");
        QStringList args{"validate"};
        for (const auto& p : presets) args << QString::fromStdString(p.string());
        const Run r = runCli(args);
        QVERIFY2(r.finished && !r.crashed && r.exitCode == 0, describe(r).c_str());
    }
};

QTEST_GUILESS_MAIN(CliTest)
#include "cli_test.moc"
