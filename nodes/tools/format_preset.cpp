// pyrograph-format-preset FILE...: rewrites presets in canonical form (migrating old versions).
// Used to keep presets/*.json canonical, which the tests check.
#include <exception>
#include <iostream>
#include <string>

#include "pyrograph/nodes/preset.h"

int main(int argc, char** argv) {
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
        std::cout << "usage: pyrograph-format-preset FILE...\n"
                     "Loads each preset (migrating older versions) and saves it back in canonical form.\n";
        return argc < 2 ? 2 : 0;
    }
    int failures = 0;
    for (int i = 1; i < argc; ++i) {
        try {
            pyro::nodes::savePresetFile(pyro::nodes::loadPresetFile(argv[i]), argv[i]);
        } catch (const std::exception& e) {
            std::cerr << "pyrograph-format-preset: " << e.what() << "\n";
            ++failures;
        }
    }
    return failures == 0 ? 0 : 1;
}
