// Helper for atomic_save_test: saves two variants of a big graph to argv[1] alternately,
// forever, until the test SIGKILLs it. Prints "ready" once the graphs are built.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "big_graph.h"
#include "pyrograph/nodes/preset.h"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: pyrograph-save-loop FILE NODES_PER_TYPE\n");
        return 2;
    }
    try {
        const int perType = std::atoi(argv[2]);
        const pyro::nodes::Graph graphs[2] = {pyro::reliability::bigGraph(perType, 0),
                                              pyro::reliability::bigGraph(perType, 1)};
        std::printf("ready\n");
        std::fflush(stdout);
        for (unsigned long i = 1;; ++i) pyro::nodes::savePresetFile(graphs[i % 2], argv[1]);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pyrograph-save-loop: %s\n", e.what());
        return 1;
    }
}
