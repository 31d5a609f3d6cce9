// Placeholder until 'lsbench bench' lands (issue 5).
#include "harness/commands.h"
#include "harness/core/error.h"
namespace lsb {
int run_bench(const BenchOptions&) { throw InputError("'lsbench bench' is not built yet"); }
}
