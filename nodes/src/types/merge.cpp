// Merge / Reroute: gathers sources into one wire.
#include "types/types.h"

namespace pyro::nodes::types {

NodeDecl declareMerge() {
    DeclBuilder b("merge", "Merge / Reroute", "Utility");
    b.description("Gathers any number of sources into one wire, to tidy a graph or to switch a group of "
                  "emitters on and off together. Contributes nothing itself; muted, it still passes its "
                  "sources through.");
    b.passThrough();
    b.addInput("in", "Sources", PortType::Source).required().multiple().tooltip("Emitters, shapes or merges.");
    b.addOutput("out", "Source", PortType::Source).tooltip("All the sources arriving at the input.");
    b.compile([](const Node&, CompileContext&) {});
    return b.build();
}

}  // namespace pyro::nodes::types
