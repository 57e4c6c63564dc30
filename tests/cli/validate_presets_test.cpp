// "validate accepts every shipped preset": every presets/*.json validates, and each is
// reported as a good preset by name.
#include <QtTest>

#include "cli_run.h"

using namespace clitest;

class ValidatePresets : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void validateAcceptsEveryShippedPreset() {
        const auto presets = shippedPresets();
        QVERIFY2(!presets.empty(), "presets/ holds no .json file");
        QStringList args{"validate"};
        for (const auto& p : presets) args << q(p);
        const Run r = runCli(args);
        QVERIFY2(r.ok(), r.describe().c_str());
        for (const auto& p : presets) {
            const std::string line = p.string() + ": ok";
            QVERIFY2(r.out.find(line) != std::string::npos, ("no '" + line + "' in\n" + r.describe()).c_str());
        }
        // Each file on its own as well (the exit status must not depend on the others).
        for (const auto& p : presets) {
            const Run one = runCli({"validate", q(p)});
            QVERIFY2(one.ok(), (p.string() + ": " + one.describe()).c_str());
        }
    }

    void theRuntimeExportOfEveryPresetValidatesToo() {
        QTemporaryDir tmp;
        QVERIFY(tmp.isValid());
        for (const auto& p : shippedPresets()) {
            const auto out = std::filesystem::path(tmp.path().toStdString()) / p.filename();
            const Run e = runCli({"export", q(p), "--out", q(out)});
            QVERIFY2(e.ok(), (p.string() + ": " + e.describe()).c_str());
            const Run v = runCli({"validate", q(out)});
            QVERIFY2(v.ok(), (out.string() + ": " + v.describe()).c_str());
            QVERIFY2(v.out.find("runtime export") != std::string::npos, v.describe().c_str());
        }
    }
};

QTEST_GUILESS_MAIN(ValidatePresets)
#include "validate_presets_test.moc"
