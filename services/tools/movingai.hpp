#pragma once
/// MovingAI benchmark files for the tools: the readers live with the scenario format
/// (binn/world/movingai.hpp: a scenario's `map:` key reads the same `.map` files).

#include "binn/world/movingai.hpp"

namespace binn::tools {

using world::GridMap;
using world::InputError;
using world::load_map;
using world::load_scen;
using world::ScenRow;

}  // namespace binn::tools
