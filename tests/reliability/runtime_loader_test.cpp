// The runtime loader (the part a game links) returns an error value for every bad input and
// never throws past its API or aborts: on the whole bad-preset corpus, on damaged runtime
// exports in tests/data/bad/runtime, and on thousands of random mutations of real exports.
#include <QtTest>

#include <fstream>

#include <nlohmann/json.hpp>

#include "budget.h"
#include "corpus.h"
#include "mutate.h"
#include "pyrograph/core/simulation.h"
#include "pyrograph/nodes/compile.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

using namespace pyro::reliability;
namespace nodes = pyro::nodes;

namespace {

// "" when the result keeps the contract: an error names the file, an ok scene is one core accepts.
std::string contractBroken(const nodes::RuntimeLoadResult& r, const std::string& file) {
    if (!r.ok) {
        if (r.error.empty()) return "refused without a message";
        if (r.error.find(file) == std::string::npos) return "the error does not name the file: " + r.error;
        return {};
    }
    try {
        pyro::validateDescription(r.scene.simulation);
    } catch (const std::exception& e) {
        return std::string("returned ok for a scene core rejects: ") + e.what();
    }
    return {};
}

std::vector<std::pair<std::string, std::string>> presetExports() {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& p : presetFiles()) {
        const nodes::CompileResult c = nodes::compile(nodes::loadPresetFile(p));
        if (c.scene) out.emplace_back(p.filename().string(), nodes::exportRuntime(*c.scene));
    }
    return out;
}

}  // namespace

class RuntimeLoaderTest : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void theRuntimeLoaderRefusesEveryBadPresetFileWithoutThrowing() {
        for (const BadCase& c : badCases()) {
            const nodes::RuntimeLoadResult r = nodes::loadRuntimeFile(c.path);  // noexcept
            QVERIFY2(!r.ok, ("accepted as a runtime export: " + c.name).c_str());
            const std::string broken = contractBroken(r, c.path.filename().string());
            QVERIFY2(broken.empty(), (c.name + ": " + broken).c_str());
        }
    }

    void damagedRuntimeExportsAreRefusedWithFilePathAndProblemNamed() {
        const nlohmann::json manifest = nlohmann::json::parse(readFile(badDir() / "manifest.json"));
        if (!manifest.contains("runtime_cases")) QSKIP("the manifest has no runtime cases yet");
        int n = 0;
        for (const auto& item : manifest.at("runtime_cases")) {
            const std::string name = item.at("file").get<std::string>();
            const fs::path path = badDir() / "runtime" / name;
            QVERIFY2(fs::exists(path), ("missing corpus file " + path.string()).c_str());
            const nodes::RuntimeLoadResult r = nodes::loadRuntimeFile(path);
            QVERIFY2(!r.ok, ("accepted: " + name + " (" + item.value("covers", std::string()) + ")").c_str());
            const std::string broken = contractBroken(r, name);
            QVERIFY2(broken.empty(), (name + ": " + broken).c_str());
            std::vector<Alternatives> expect;
            for (const auto& part : item.at("expect")) {
                Alternatives alts;
                if (part.is_array())
                    for (const auto& a : part) alts.push_back(a.get<std::string>());
                else
                    alts.push_back(part.get<std::string>());
                expect.push_back(alts);
            }
            const std::string missing = missingPart(r.error, expect);
            QVERIFY2(missing.empty(), (name + ": " + missing + "; error was: " + r.error).c_str());
            ++n;
        }
        QVERIFY(n > 0);
    }

    void everyPresetExportLoadsBack() {
        const auto exports = presetExports();
        if (exports.empty()) QSKIP("no preset compiles yet");
        for (const auto& [name, text] : exports) {
            const nodes::RuntimeLoadResult r = nodes::loadRuntime(text, name);
            QVERIFY2(r.ok, (name + ": " + r.error).c_str());
            QVERIFY2(contractBroken(r, name).empty(), name.c_str());
        }
    }

    // Random damage to real exports: the loader returns (it is noexcept, so a throw would
    // terminate this test), and either refuses with the file named or returns a scene core takes.
    void theRuntimeLoaderNeverThrowsOnRandomMutations() {
        const auto exports = presetExports();
        if (exports.empty()) QSKIP("no preset compiles yet");
        const int perPreset = budget(150, 1500, 10000);
        int refused = 0, accepted = 0;
        Mutator mutator(20261213);
        for (const auto& [name, text] : exports) {
            for (int i = 0; i < perPreset; ++i) {
                std::string damaged = text;
                const int rounds = 1 + i % 3;
                for (int k = 0; k < rounds; ++k) damaged = mutator.mutate(damaged);
                const nodes::RuntimeLoadResult r = nodes::loadRuntime(damaged, "mutant.json");
                const std::string broken = contractBroken(r, "mutant.json");
                if (!broken.empty()) {
                    const fs::path keep = binaryDir() / "runtime-mutant-failure.json";
                    std::ofstream(keep, std::ios::binary) << damaged;
                    QFAIL((name + " mutation " + std::to_string(i) + ": " + broken + " (input kept in " +
                           keep.string() + ")").c_str());
                }
                (r.ok ? accepted : refused)++;
            }
        }
        qInfo("%d mutants refused, %d accepted as valid scenes", refused, accepted);
        QVERIFY(refused > 0);
    }
};

QTEST_GUILESS_MAIN(RuntimeLoaderTest)
#include "runtime_loader_test.moc"
