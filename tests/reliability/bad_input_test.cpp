// Every malformed preset of tests/data/bad is refused, by loadPresetFile or by validate,
// with a message naming the file (load errors), the JSON path or node id, and the problem.
#include <QtTest>

#include <exception>
#include <set>

#include "corpus.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/preset.h"

using namespace pyro::reliability;
namespace nodes = pyro::nodes;

namespace {

struct Refusal {
    bool refused = false;
    bool atLoad = false;
    std::string message;
    std::string unexpected;  // an exception that is not part of the contract
};

Refusal tryLoad(const fs::path& path) {
    Refusal r;
    try {
        const nodes::Graph g = nodes::loadPresetFile(path);
        // compile() validates first and adds what only compilation finds (e.g. fractions above 1).
        const nodes::CompileResult compiled = nodes::compile(g);
        for (const nodes::Issue& issue : compiled.issues) {
            if (issue.severity != nodes::Severity::Error) continue;
            r.refused = true;
            r.message += path.filename().string() + ": " + issue.toString() + "\n";
        }
        if (nodes::hasErrors(nodes::validate(g)) && !r.refused)
            r.unexpected = "validate found errors that compile did not report";
        if (r.refused == compiled.scene.has_value())
            r.unexpected = "compile returned a scene exactly when it reported errors";
    } catch (const nodes::PresetError& e) {
        r.refused = true;
        r.atLoad = true;
        r.message = e.what();
        if (e.problem().empty()) r.unexpected = "PresetError with an empty problem";
        if (e.file().find(path.filename().string()) == std::string::npos)
            r.unexpected = "PresetError::file() is '" + e.file() + "'";
    } catch (const std::exception& e) {
        r.unexpected = std::string("threw something other than PresetError: ") + e.what();
    }
    return r;
}

}  // namespace

class BadInputTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void everyBadFileIsRefusedWithFilePathAndProblemNamed_data() {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("index");
        const auto cases = badCases();
        QVERIFY2(cases.size() >= 30, "the manifest lists too few cases");
        for (int i = 0; i < int(cases.size()); ++i)
            QTest::newRow(cases[i].name.c_str()) << QString::fromStdString(cases[i].name) << i;
    }
    void everyBadFileIsRefusedWithFilePathAndProblemNamed() {
        QFETCH(int, index);
        const BadCase c = badCases()[std::size_t(index)];
        if (!c.openFinding.empty()) QSKIP(("open finding: " + c.openFinding).c_str());
        const Refusal r = tryLoad(c.path);
        QVERIFY2(r.unexpected.empty(), r.unexpected.c_str());
        QVERIFY2(r.refused, ("accepted: " + c.covers).c_str());
        if (r.atLoad)
            QVERIFY2(r.message.find(c.path.filename().string()) != std::string::npos,
                     ("the message does not name the file: " + r.message).c_str());
        const std::string missing = missingPart(r.message, c.expect);
        QVERIFY2(missing.empty(), (c.covers + ": " + missing + "; message was: " + r.message).c_str());
        qInfo("%s -> %s", c.name.c_str(), r.message.substr(0, 300).c_str());
    }

    // Every committed file in tests/data/bad is described by the manifest, so none goes untested.
    void everyCorpusFileHasAnExpectation() {
        std::set<std::string> listed;
        for (const auto& c : badCases())
            if (c.generate.empty()) listed.insert(c.name);
        for (const auto& p : filesUnder(badDir())) {
            const std::string rel = fs::relative(p, badDir()).generic_string();
            if (rel == "manifest.json" || rel.rfind("runtime/", 0) == 0 || rel == "README.md" ||
                p.extension() == ".py")
                continue;
            QVERIFY2(listed.count(rel), ("no manifest entry for " + rel).c_str());
        }
    }

    // The shipped presets are the valid half of the corpus: all of them load and validate.
    void everyShippedPresetIsAccepted() {
        const auto presets = presetFiles();
        if (presets.empty()) QSKIP("presets/ is empty");
        for (const auto& p : presets) {
            const Refusal r = tryLoad(p);
            QVERIFY2(r.unexpected.empty(), r.unexpected.c_str());
            QVERIFY2(!r.refused, (p.filename().string() + ": " + r.message).c_str());
        }
    }
};

QTEST_GUILESS_MAIN(BadInputTest)
#include "bad_input_test.moc"
