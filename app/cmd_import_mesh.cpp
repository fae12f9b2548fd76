// placeholder until import-mesh lands
#include "app/commands.h"
#include "sim/error.h"
namespace toponav::app {
int cmd_import_mesh(const ImportMeshArgs&) { throw sim::Error("import-mesh", "not implemented yet"); }
}  // namespace toponav::app
