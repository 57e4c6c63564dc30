// A large graph for the kill-during-save test: many nodes of every type, so that one save
// writes megabytes and a SIGKILL lands in the middle of it. `variant` changes every node's
// position and the name, so the two variants are different graphs with the same structure.
#pragma once

#include "pyrograph/nodes/graph.h"

namespace pyro::reliability {

nodes::Graph bigGraph(int nodesPerType, int variant);

}  // namespace pyro::reliability
