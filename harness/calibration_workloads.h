#pragma once
/// The workloads `lsbench calibrate` times to price the parts of a walk (harness/cost_model.h):
/// small generated scenes and rays, each made so that one or two parts dominate (empty cells,
/// node walks, leaves and blocks, exact tests, lookups, lines missed by a 32 KiB, a 512 KiB or
/// a 16 MiB cache), traced by the real N-tree and line space. Deterministic: the same on every machine.
#include <cstdint>
#include <string>
#include <vector>

#include "core/ray.h"
#include "core/scene.h"

namespace lsb {

struct CalibrationWorkload {
    std::string name;   ///< what it isolates, e.g. "empty cells N=16"
    int scene = 0;      ///< index into calibration_scenes()
    std::string accel;  ///< structure argument (HARNESS.md, "Structures"), e.g. "ntree:N=8,d=2,leaf=1"
    std::vector<Ray> rays;
    bool any_hit = false;  ///< traced as shadow rays (occluded) instead of closest hit
};

/// The scenes the workloads trace, finalized; built once, shared by the workloads.
std::vector<Scene> calibration_scenes();
/// The workloads over those scenes.
std::vector<CalibrationWorkload> calibration_workloads();

}  // namespace lsb
