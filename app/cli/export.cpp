// export FILE --out OUT: write the flattened, editor-free runtime export of a preset.
#include <iostream>

#include "cli.h"
#include "pyrograph/nodes/runtime.h"

namespace pyro::cli {

int runExport(int argc, char** argv) {
    static const CommandSpec spec{
        "export",
        "FILE --out OUT",
        "Compile a preset and write its runtime export: the JSON a game loads with core and the\n"
        "Qt-free part of nodes, which simulates bit for bit like the preset.",
        "OUT '-' writes to stdout. The file is written to a temporary name and renamed, so an\n"
        "existing OUT is never left half written.",
        {{"--out", "OUT", "output file (required)"}},
        1,
        1};
    Args args(spec, argc, argv, 2);
    if (args.help()) {
        std::cout << spec.helpText();
        return kExitOk;
    }
    const auto out = args.value("--out");
    if (!out || out->empty()) throw UsageError("--out OUT is required");
    LoadedScene s = loadScene(args.positional()[0]);
    writeOutput(*out, nodes::exportRuntime(s.scene));
    if (*out != "-" && stderrIsTerminal())
        std::cerr << "wrote " << *out << " ('" << s.scene.simulation.name << "')\n";
    return kExitOk;
}

}  // namespace pyro::cli
