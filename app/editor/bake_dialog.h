// Bake VDB: a settings dialog, then the bake on a worker thread with a QProgressDialog whose
// Cancel stops it between frames. Only whole frames ever carry final file names.
#pragma once

#include <QString>

#include "pyrograph/nodes/scene.h"

class QWidget;

namespace pyro::editor {

// Asks for the folder and frame range, bakes, and reports which frames were written.
void runBakeDialog(const nodes::CompiledScene& scene, const QString& name, QWidget* parent);

}  // namespace pyro::editor
