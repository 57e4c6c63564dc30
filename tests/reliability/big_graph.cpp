#include "big_graph.h"

#include <string>

namespace pyro::reliability {

nodes::Graph bigGraph(int nodesPerType, int variant) {
    nodes::Graph g;
    g.name = variant == 0 ? "kill-test-old" : "kill-test-new";
    g.description = "variant " + std::to_string(variant);
    int k = 0;
    for (const nodes::NodeDecl& decl : nodes::nodeTypes()) {
        const int count = decl.unique ? 1 : nodesPerType;
        for (int i = 0; i < count; ++i, ++k) {
            nodes::NodeMeta meta;
            meta.x = 10.0 * k + 0.25 * variant;
            meta.y = -3.0 * i - 0.5 * variant;
            meta.collapsed = (k + variant) % 2 == 0;
            g.addNode(decl.type, decl.type + "_" + std::to_string(i), meta);
        }
    }
    return g;
}

}  // namespace pyro::reliability
