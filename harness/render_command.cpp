// Placeholder until 'lsbench render' lands (issue 5).
#include "harness/commands.h"
#include "harness/core/error.h"
namespace lsb {
int run_render(const RenderOptions&) { throw InputError("'lsbench render' is not built yet"); }
}
