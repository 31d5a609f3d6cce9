// Placeholder until the grid lands (issue 3): refuses with a clear error.
#include "baselines/grid_accel.h"
#include "harness/core/error.h"
namespace lsb {
std::unique_ptr<Accel> make_grid_accel(int) { throw InputError("structure 'grid' is not built yet"); }
}
