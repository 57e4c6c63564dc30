// pyrograph-cli: validate, simulate, bake, export and benchmark fire presets without the editor.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "cli.h"
#include "pyrograph/core/errors.h"

namespace {

const char* kUsage =
    "usage: pyrograph-cli COMMAND [ARGS] [--help]\n"
    "\n"
    "Headless tools for Pyrograph fire and smoke presets.\n"
    "\n"
    "commands:\n"
    "  validate FILE...                    check presets or runtime exports\n"
    "  simulate FILE --frames N [...]      run frames, write statistics and a state dump\n"
    "  bake FILE --frames A-B --out DIR    write one OpenVDB file per frame\n"
    "  export FILE --out OUT               write the runtime export a game loads\n"
    "  bench FILE [...]                    time steady-state steps per stage\n"
    "  bench --velocity | --bandwidth      velocity-solver and memory-bandwidth benchmarks\n"
    "\n"
    "FILE is a preset (\"format\": \"pyrograph-preset\") or a runtime export\n"
    "(\"format\": \"pyrograph-runtime\"). Run 'pyrograph-cli COMMAND --help' for details.\n"
    "Exit status: 0 success, 1 bad input or failure, 2 bad command line, 130 interrupted.\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace pyro::cli;
    if (argc < 2) {
        std::cerr << kUsage;
        return kExitUsage;
    }
    const std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::cout << kUsage;
        return kExitOk;
    }
    installSignalHandlers();
    try {
        if (cmd == "validate") return runValidate(argc, argv);
        if (cmd == "simulate") return runSimulate(argc, argv);
        if (cmd == "bake") return runBake(argc, argv);
        if (cmd == "export") return runExport(argc, argv);
        if (cmd == "bench" || cmd == "bench-velocity" || cmd == "bench-bandwidth") return runBench(argc, argv);
        std::cerr << "pyrograph-cli: unknown command '" << cmd << "'\n\n" << kUsage;
        return kExitUsage;
    } catch (const UsageError& e) {
        std::cerr << "pyrograph-cli " << cmd << ": " << e.what() << "\n(see 'pyrograph-cli " << cmd << " --help')\n";
        return kExitUsage;
    } catch (const Failure& e) {
        std::cerr << "pyrograph-cli " << cmd << ": error: " << e.what() << "\n";
        return kExitFailure;
    } catch (const pyro::Error& e) {
        std::cerr << "pyrograph-cli " << cmd << ": error: " << e.what() << "\n";
        return kExitFailure;
    } catch (const std::bad_alloc&) {
        std::cerr << "pyrograph-cli " << cmd << ": error: out of memory\n";
        return kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << "pyrograph-cli " << cmd << ": error: " << e.what() << "\n";
        return kExitFailure;
    }
}
