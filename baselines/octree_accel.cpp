// Placeholder until the octree lands (issue 3): refuses with a clear error.
#include "baselines/octree_accel.h"
#include "harness/core/error.h"
namespace lsb {
std::unique_ptr<Accel> make_octree_accel(int, int) { throw InputError("structure 'octree' is not built yet"); }
}
