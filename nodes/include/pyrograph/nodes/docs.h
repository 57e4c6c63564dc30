// Reference documentation generated from the node declarations (docs/nodes.md).
#pragma once

#include <string>

namespace pyro::nodes {

// The complete Markdown text of docs/nodes.md, generated from nodeTypes().
std::string nodeReferenceMarkdown();
// The JSON Schema of preset version 2 (docs/preset.schema.json), generated from nodeTypes().
std::string presetSchemaJson();

}  // namespace pyro::nodes
