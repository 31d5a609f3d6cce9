#pragma once
/// `bruteforce`: every ray against every primitive; the ground truth on small scenes.
#include <memory>

#include "core/accel.h"

namespace lsb {
std::unique_ptr<Accel> make_bruteforce_accel();
}
