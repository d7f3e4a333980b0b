#pragma once
// One run of binn-world (issue 19: its 520-line run() split into named steps): the run folder,
// the DDS entities, the wait for the robots, the lockstep (or real-time) tick loop, and the
// verdict with its summary.
#include <cstdint>
#include <string>

#include "binn/scenario/scenario.hpp"

namespace binn::world {

struct WorldOptions {
  int domain{0};
  std::string profile;       ///< empty: the default (this host only)
  std::string out_dir;       ///< the run folder; empty: none
  double late_timeout{2.0};  ///< lockstep: seconds to wait for a robot's answer to a tick
  double real_time{0.0};     ///< > 0: simulated time runs at this × the wall clock; 0: lockstep
  double ready_wait{30.0};   ///< seconds to wait for every robot before tick 0
  int observers{0};          ///< readers beside the robots that must have matched before tick 0
  double exclusive_wait{1.0};  ///< seconds to look for another world on the domain; 0: do not look
  std::uint64_t run_id{0};   ///< carried in binn/world/map
  int end_fd{-1};            ///< >= 0: "ended" written here (then closed) before the summary is published
};

/// Runs scenario `sc` to its end. @returns binn-world's exit code: 0 success, 1 not, 4 held with
/// deviations, 2 bad input (the run folder, another world on the domain), 3 a world, DDS or file
/// failure.
int run_world(const scenario::Scenario& sc, const WorldOptions& o);

}  // namespace binn::world
