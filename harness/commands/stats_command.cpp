// lsbench stats: what a structure is once built, without tracing: build time, memory by part
// and the counts that describe its shape (inner nodes, leaves, references, ...).
#include <fmt/format.h>

#include "core/error.h"
#include "core/units.h"
#include "harness/built_accel.h"
#include "harness/commands/commands.h"
#include "io/scene_loader.h"

namespace lsb {

int run_stats(const StatsOptions& o) {
    if (o.accels.empty()) throw InputError("stats needs at least one --accel");
    std::vector<AccelSpec> specs;
    for (const auto& a : o.accels) specs.push_back(parse_accel_spec(a));
    const Scene scene = load_scene(o.scene);
    fmt::print("stats {}: {} primitives\n", scene.name, scene.prim_count());
    for (const AccelSpec& spec : specs) {
        const BuiltAccel built = build_structure(spec, scene, {o.threads, o.memory_budget_bytes});
        const MemoryReport m = built.accel->memory();
        fmt::print("{}: built in {:.3f} s, {} ({} bytes)\n", spec.canonical(), built.build_s, format_bytes(m.total()),
                   m.total());
        for (const auto& [part, bytes] : m.parts) fmt::print("  memory {}: {} ({} bytes)\n", part, format_bytes(bytes), bytes);
        for (const auto& [what, count] : built.accel->shape()) fmt::print("  {}: {}\n", what, count);
    }
    return 0;
}

}  // namespace lsb
