// pyrograph-gen-docs [--schema] [OUT]: writes docs/nodes.md (or, with --schema,
// docs/preset.schema.json) to OUT or stdout, generated from the node declarations.
#include <exception>
#include <iostream>
#include <string>

#include "pyrograph/nodes/docs.h"
#include "pyrograph/nodes/preset.h"

int main(int argc, char** argv) {
    bool schema = false;
    std::string out;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::cout << "usage: pyrograph-gen-docs [--schema] [OUT]\n"
                         "Writes the node reference (docs/nodes.md), or with --schema the preset JSON Schema\n"
                         "(docs/preset.schema.json), generated from the node declarations, to OUT or stdout.\n";
            return 0;
        }
        if (a == "--schema") schema = true;
        else if (out.empty()) out = a;
        else {
            std::cerr << "pyrograph-gen-docs: too many arguments (see --help)\n";
            return 2;
        }
    }
    const std::string text = schema ? pyro::nodes::presetSchemaJson() : pyro::nodes::nodeReferenceMarkdown();
    if (out.empty()) {
        std::cout << text;
        return 0;
    }
    try {
        pyro::nodes::writeFileAtomically(out, text);
    } catch (const std::exception& e) {
        std::cerr << "pyrograph-gen-docs: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
