// "bad input exits non-zero with file and problem named": every command refuses a broken
// file with a non-zero exit status and a message naming the file, where in it (JSON path or
// node and parameter) and what is wrong.
#include <QtTest>

#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "pyrograph/nodes/preset.h"
#include "pyrograph/nodes/runtime.h"

using namespace clitest;
namespace fs = std::filesystem;

namespace {

// JSON pointer of the first number inside `j` (depth first), replaced by a string.
bool breakFirstNumber(nlohmann::ordered_json& j, const std::string& at, std::string& pointer) {
    if (j.is_number() && !j.is_boolean()) {
        j = "not a number";
        pointer = at;
        return true;
    }
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it)
            if (it.key() != "format" && it.key() != "version" && breakFirstNumber(it.value(), at + "/" + it.key(), pointer))
                return true;
    } else if (j.is_array()) {
        for (std::size_t i = 0; i < j.size(); ++i)
            if (breakFirstNumber(j[i], at + "/" + std::to_string(i), pointer)) return true;
    }
    return false;
}

}  // namespace

class BadInput : public QObject {
    Q_OBJECT
    QTemporaryDir tmp_;
    fs::path dir_;
    fs::path campfire_;

    fs::path file(const std::string& name) const { return dir_ / name; }

    // The command fails cleanly and its message names the file and every `expect` text.
    void refuses(const QStringList& args, const fs::path& bad, const std::vector<std::string>& expect) {
        const Run r = runCli(args);
        const std::string all = r.out + r.err;
        QVERIFY2(r.finished && !r.crashed, r.describe().c_str());
        QVERIFY2(r.exitCode != 0, ("accepted " + bad.string() + ": " + r.describe()).c_str());
        QVERIFY2(r.err.find(bad.filename().string()) != std::string::npos,
                 ("the message does not name the file: " + r.describe()).c_str());
        for (const auto& e : expect)
            QVERIFY2(all.find(e) != std::string::npos, ("the message lacks '" + e + "': " + r.describe()).c_str());
    }

    void refusedByEveryCommand(const fs::path& bad, const std::vector<std::string>& expect) {
        const QString out = q(dir_ / "out");
        refuses({"validate", q(bad)}, bad, expect);
        refuses({"simulate", q(bad), "--frames", "1"}, bad, expect);
        refuses({"bake", q(bad), "--frames", "1-1", "--out", out}, bad, expect);
        refuses({"export", q(bad), "--out", q(dir_ / "export.json")}, bad, expect);
        refuses({"bench", q(bad), "--frames", "1"}, bad, expect);
        QVERIFY2(!fs::exists(dir_ / "export.json"), "export wrote a file for bad input");
    }

private Q_SLOTS:
    void initTestCase() {
        QVERIFY(tmp_.isValid());
        dir_ = tmp_.path().toStdString();
        campfire_ = sourceDir() / "presets" / "campfire.json";
        QVERIFY2(fs::exists(campfire_), "presets/campfire.json is missing");
    }

    void aMissingFileIsNamed() { refusedByEveryCommand(file("missing.json"), {"no such file"}); }

    void aDirectoryIsNamed() {
        fs::create_directories(file("folder.json"));
        refusedByEveryCommand(file("folder.json"), {"directory"});
    }

    void truncatedJsonIsNamed() {
        const std::string text = readAll(campfire_);
        writeAll(file("truncated.json"), text.substr(0, text.size() / 2));
        refusedByEveryCommand(file("truncated.json"), {});
    }

    void anUnknownFormatIsNamed() {
        writeAll(file("wrong-format.json"), R"({"format": "somebody-elses-format", "version": 1, "nodes": []})");
        refusedByEveryCommand(file("wrong-format.json"), {"format"});
    }

    void anOutOfRangeParameterNamesTheNodeAndParameter() {
        pyro::nodes::Graph g = pyro::nodes::graphFromString(readAll(campfire_), campfire_.string());
        std::string nodeId, paramId;
        for (const auto& n : g.nodes()) {
            for (const auto& p : n.decl().params) {
                if (p.type == pyro::nodes::ParamType::Float && p.max < 1e6) {
                    nodeId = n.id;
                    paramId = p.id;
                    g.setParam(n.id, p.id, p.max * 2.0 + 1.0);
                    break;
                }
            }
            if (!nodeId.empty()) break;
        }
        QVERIFY2(!nodeId.empty(), "campfire has no bounded float parameter to break");
        writeAll(file("out-of-range.json"), pyro::nodes::graphToString(g));
        refusedByEveryCommand(file("out-of-range.json"), {nodeId, paramId});
    }

    void aBrokenRuntimeExportNamesTheJsonPath() {
        const fs::path good = file("campfire-runtime.json");
        const Run e = runCli({"export", q(campfire_), "--out", q(good)});
        QVERIFY2(e.ok(), e.describe().c_str());
        auto doc = nlohmann::ordered_json::parse(readAll(good));
        std::string pointer;
        QVERIFY2(breakFirstNumber(doc, "", pointer), "the export holds no number");
        writeAll(file("broken-runtime.json"), doc.dump(1));
        refusedByEveryCommand(file("broken-runtime.json"), {pointer});
    }

    // Nesting deeper than the loaders' limit is refused before any parser descends into it,
    // inside a preset's parameter and inside a runtime export alike: a plain parse of 50,000
    // nested arrays overflowed the stack.
    void aDocumentNested100000DeepIsRefusedNotACrash() {
        const std::string deep = std::string(100000, '[') + std::string(100000, ']');
        writeAll(file("deep-preset.json"),
                 R"({"format": "pyrograph-preset", "version": 2, "name": "deep", "nodes": [{"id": "e", "type": "emitter", "params": {"vorton_rate": )" +
                     deep + "}}], \"connections\": []}");
        refusedByEveryCommand(file("deep-preset.json"), {"/nodes/0/params/vorton_rate/0/0", "nested more than"});
        writeAll(file("deep-runtime.json"), R"({"format": ")" + std::string(pyro::nodes::kRuntimeFormat) +
                                                R"(", "version": 1, "simulation": )" + deep + "}");
        refusedByEveryCommand(file("deep-runtime.json"), {"/simulation/0/0", "nested more than"});
    }

    // A device is refused as input before it is read: /dev/zero never ends.
    void aDeviceIsRefusedNotReadForever() {
        if (!fs::exists("/dev/zero")) QSKIP("no /dev/zero");
        refuses({"validate", "/dev/zero"}, "/dev/zero", {"not a regular file"});
        refuses({"simulate", "/dev/zero", "--frames", "1"}, "/dev/zero", {"not a regular file"});
    }

    // Outputs are checked before the run: a missing directory fails at once and leaves no
    // other output behind, and two outputs naming one file are refused (one would be lost).
    void outputsThatCannotBeWrittenAreRefusedBeforeTheRun() {
        const fs::path stats = file("stats.json");
        const Run missingDir = runCli({"simulate", q(campfire_), "--frames", "2", "--stats-json", q(stats), "--dump",
                                       q(file("no-such-dir") / "dump.json")});
        QVERIFY2(missingDir.finished && !missingDir.crashed && missingDir.exitCode == 1, missingDir.describe().c_str());
        QVERIFY2(missingDir.err.find("no-such-dir") != std::string::npos, missingDir.describe().c_str());
        QVERIFY2(!fs::exists(stats), "the statistics were written although the dump could not be");
        const Run same = runCli({"simulate", q(campfire_), "--frames", "2", "--stats-json", q(stats), "--dump",
                                 q(dir_ / "." / "stats.json")});
        QVERIFY2(same.finished && !same.crashed && same.exitCode == 2, same.describe().c_str());
        QVERIFY2(same.err.find("same file") != std::string::npos, same.describe().c_str());
    }

    // Writing to a device writes into it: /dev/null stays a device (a rename over it would
    // have replaced it with a regular file, for root).
    void anExportToDevNullLeavesTheDevice() {
        if (!fs::is_character_file("/dev/null")) QSKIP("no /dev/null");
        const Run r = runCli({"export", q(campfire_), "--out", "/dev/null"});
        QVERIFY2(r.ok(), r.describe().c_str());
        QVERIFY2(fs::is_character_file("/dev/null"), "/dev/null is no longer a device");
    }

    void badCommandLinesExitWithStatusTwo() {
        for (const QStringList& args : {QStringList{"simulate", q(campfire_)},
                                        QStringList{"simulate", q(campfire_), "--frames", "lots"},
                                        QStringList{"simulate", q(campfire_), "--frames", "3", "--threads", "0"},
                                        QStringList{"bake", q(campfire_), "--frames", "5-2", "--out", q(dir_)},
                                        QStringList{"bake", q(campfire_), "--frames", "1-2"},
                                        QStringList{"export", q(campfire_)},
                                        QStringList{"validate"},
                                        QStringList{"simulate", q(campfire_), "--frames", "1", "--bogus"},
                                        QStringList{"transmogrify"}}) {
            const Run r = runCli(args);
            QVERIFY2(r.finished && !r.crashed && r.exitCode == 2, (args.join(' ').toStdString() + ": " + r.describe()).c_str());
            QVERIFY2(!r.err.empty(), "no message");
        }
    }
};

QTEST_GUILESS_MAIN(BadInput)
#include "bad_input_test.moc"
