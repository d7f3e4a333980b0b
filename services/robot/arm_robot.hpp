#pragma once
/// binn-robot's service for an arm robot (kind: arm): joint-lattice planning and NN + PD
/// tracking over DDS (docs/arm.md).

#include <string>

#include "binn/world/scenario.hpp"

namespace binn::robot {

/// Runs arm `id` of the scenario until the world's summary or a stop signal. log_dir not empty:
/// writes its tracking log arm-ID.csv there (binn render draws it). @returns the exit code.
int run_arm(const binn::world::Scenario& sc, const std::string& id, int domain, const std::string& profile,
            const std::string& log_dir);

}  // namespace binn::robot
