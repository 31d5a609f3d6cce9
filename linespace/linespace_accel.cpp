// Placeholder until the N-tree lands (issue 4): refuses with a clear error.
#include "linespace/linespace_accel.h"
#include "harness/core/error.h"
namespace lsb {
std::unique_ptr<Accel> make_ntree_accel(int, int, bool) { throw InputError("structure 'ntree' is not built yet"); }
}
