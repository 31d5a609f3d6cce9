// Placeholder until 'lsbench sweep' lands (issue 5).
#include "harness/commands.h"
#include "harness/core/error.h"
namespace lsb {
int run_sweep(const SweepOptions&) { throw InputError("'lsbench sweep' is not built yet"); }
}
