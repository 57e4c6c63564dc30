// validate FILE...: load, validate and compile each file; report every problem found.
#include <iostream>

#include "cli.h"

namespace pyro::cli {

int runValidate(int argc, char** argv) {
    static const CommandSpec spec{
        "validate",
        "FILE...",
        "Check presets or runtime exports: JSON syntax, format and version, node types,\n"
        "parameter ranges, wiring and the simulation description they compile to.",
        "Prints 'FILE: ok' per good file on stdout and each problem as\n"
        "'FILE: error: <JSON path or node>: <problem>' on stderr (warnings likewise).\n"
        "Exit status 0 when every file is usable, 1 when any has an error.",
        {{"--quiet", "", "print nothing for good files"}},
        1,
        -1};
    Args args(spec, argc, argv, 2);
    if (args.help()) {
        std::cout << spec.helpText();
        return kExitOk;
    }
    const bool quiet = args.has("--quiet");
    int bad = 0;
    const auto& files = args.positional();
    ProgressBar bar("validate", double(files.size()), stderrIsTerminal() && files.size() > 8);
    for (std::size_t n = 0; n < files.size(); ++n) {
        const std::string& f = files[n];
        LoadedScene s;
        std::vector<std::string> errors;
        const bool ok = checkScene(f, s, errors);
        for (const auto& i : s.issues)
            std::cerr << f << ": warning: " << i.toString() << "\n";
        if (!ok) {
            ++bad;
            for (const auto& e : errors) std::cerr << e << "\n";
        } else if (!quiet) {
            std::cout << f << ": ok (" << (s.runtime ? "runtime export" : "preset") << " '" << s.scene.simulation.name
                      << "'";
            if (!s.runtime) std::cout << ", " << s.nodeCount << " nodes";
            if (!s.issues.empty()) std::cout << ", " << s.issues.size() << " warning" << (s.issues.size() == 1 ? "" : "s");
            std::cout << ")\n";
        }
        bar.update(double(n + 1), f);
        if (gInterrupted) return kExitInterrupted;
    }
    bar.finish();
    std::cout.flush();
    if (!std::cout) throw Failure("<stdout>: write error");  // e.g. > /dev/full: the "ok" lines were lost
    if (bad) {
        std::cerr << bad << " of " << files.size() << " file" << (files.size() == 1 ? "" : "s") << " failed validation\n";
        return kExitFailure;
    }
    return kExitOk;
}

}  // namespace pyro::cli
