// docs/nodes.md is generated from the declarations and must be up to date.
#include <filesystem>
#include <fstream>

#include <QtTest/QtTest>

#include <nlohmann/json.hpp>

#include "pyrograph/nodes/declaration.h"
#include "pyrograph/nodes/docs.h"

namespace {
std::string readAll(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
const std::filesystem::path kSource = PYROGRAPH_SOURCE_DIR;
}  // namespace

class NodeDocsAreUpToDate : public QObject {
    Q_OBJECT
private Q_SLOTS:
    void docsNodesMdIsUpToDate() {
        const std::string onDisk = readAll(kSource / "docs/nodes.md");
        QVERIFY2(onDisk == pyro::nodes::nodeReferenceMarkdown(),
                 "docs/nodes.md is stale: run `pyrograph-gen-docs docs/nodes.md` from the source directory");
    }

    void everyDeclarationIsComplete() {
        for (const pyro::nodes::NodeDecl& d : pyro::nodes::nodeTypes()) {
            QVERIFY2(!d.description.empty(), d.type.c_str());
            QVERIFY2(bool(d.compile), d.type.c_str());
            for (const auto& p : d.params) {
                const std::string what = d.type + "." + p.id;
                QVERIFY2(!p.tooltip.empty() && !p.label.empty(), what.c_str());
                QVERIFY2(p.min <= p.softMin && p.softMin <= p.softMax && p.softMax <= p.max, what.c_str());
                if (p.type == pyro::nodes::ParamType::Enum) QVERIFY2(!p.options.empty(), what.c_str());
            }
        }
    }

    void docsPresetSchemaIsUpToDate() {
        QVERIFY2(readAll(kSource / "docs/preset.schema.json") == pyro::nodes::presetSchemaJson(),
                 "docs/preset.schema.json is stale: run `pyrograph-gen-docs --schema docs/preset.schema.json`");
    }

    void theSchemaIsJsonAndNamesEveryNodeType() {
        const auto schema = nlohmann::json::parse(readAll(kSource / "docs/preset.schema.json"));
        QVERIFY(schema.contains("$schema"));
        const std::string text = schema.dump();
        for (const pyro::nodes::NodeDecl& d : pyro::nodes::nodeTypes())
            QVERIFY2(text.find("\"" + d.type + "\"") != std::string::npos, d.type.c_str());
    }
};

QTEST_APPLESS_MAIN(NodeDocsAreUpToDate)
#include "docs_test.moc"
