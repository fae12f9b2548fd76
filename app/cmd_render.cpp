// placeholder until the debugger lands
#include "app/commands.h"
#include "sim/error.h"
namespace toponav::app {
int cmd_render(const RenderArgs&) { throw sim::Error("render", "not implemented yet"); }
int cmd_gui(const GuiArgs&) { throw sim::Error("gui", "not implemented yet"); }
}  // namespace toponav::app
