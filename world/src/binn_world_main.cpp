// binn-world — the Box2D world of a scenario over DDS, in lockstep: publish tick k with every
// robot's pose, wait until every live robot has answered k (or a timeout: the robot is
// reported late and its last command stands), step, report contacts, repeat; then a summary.
// A robot whose state writer loses liveliness (killed, hung, cut off) is reported lost: its
// body holds where it stands, the world stops waiting for it, and the peers keep avoiding it
// (they see its pose); a robot with the same id that says hello again rejoins from there.
// The run itself: world_run.cpp.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <spdlog/spdlog.h>

#include "binn/dds/participant.hpp"
#include "binn/scenario/scenario.hpp"
#include "binn/service/service.hpp"
#include "world_run.hpp"

int main(int argc, char** argv) {
  spdlog::set_pattern("binn-world: %^%l%$: %v");
  CLI::App app{"binn-world — the Box2D world of a scenario over DDS (lockstep)"};
  app.footer("Exit codes: 0 the scenario succeeded, 1 it did not, 4 every check held but some are deviations from the thesis "
             "(the scenario's `deviation:` claims: binn measures something else than the thesis states), 2 bad input (the scenario, an option, an --out that cannot be a "
             "run folder, a --domain where another world runs, --security credentials that cannot be used: the file named), 3 a world, DDS or file failure (robots not ready within --ready-timeout; the run folder's "
             "scenario copy or summary.json could not be written: the message names the file and why).");
  std::string scenario, profile, out;
  int domain = 0;
  double late = 0.0, real_time = 0.0;
  app.add_option("scenario", scenario, "scenario file (YAML)")->required();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--profile", profile, binn::dds::kProfileOptionHelp);
  app.add_option("--out", out,
                 "run folder: scenario.yaml (a copy) and summary.json (trajectories, collisions, the checks of the "
                 "scenario's success criteria and expectations, events)");
  app.add_option("--late-timeout", late,
                 "lockstep: seconds to wait for a robot's answer to a tick (default: 2 + 0.05 per robot: a tick of many "
                 "robot processes on few cores takes longer)")
      ->check(CLI::PositiveNumber);
  double ready_wait = 0;
  app.add_option("--ready-timeout", ready_wait,
                 "seconds to wait for every robot to be discovered and ready before the first tick (default: 30 + 1.5 per robot)")
      ->check(CLI::PositiveNumber);
  app.add_option("--real-time", real_time,
                 "real-time mode: simulated time runs at FACTOR x the wall clock (ticks due on the clock from tick 0's "
                 "answers on; a robot that has not answered keeps its last command; a world that falls behind slips "
                 "its schedule: summary.json's slipped_ticks, slip_s); default: lockstep")
      ->check(CLI::PositiveNumber);
  int observers = 0;
  app.add_option("--observers", observers,
                 "readers beside the robots that must have matched the clock, pose and obstacle writers before tick 0 "
                 "(binn launch --observers N; its --record's recorder: 1), so that they get every tick (docs/topics.md)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  double exclusive_wait = 1.0;
  app.add_option("--exclusive-wait", exclusive_wait,
                 "seconds to look for another world's binn/clock writer on the domain before starting (found and still there "
                 "after a lease: refuse to start, exit 2); 0: do not look")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  std::string run_id_text;
  app.add_option("--run-id", run_id_text,
                 "this run's id, 1 to 16 hex digits (binn launch gives the world and its robots one; default: random), "
                 "carried in binn/world/map: a robot started with --run-id takes only the world of its run")
      ->check(binn::service::check_run_id);
  std::string security;
  app.add_option("--security", security, binn::dds::kSecurityOptionHelp);
  int end_fd = -1;
  app.add_option("--end-fd", end_fd,
                 "an open file descriptor (a pipe from a supervisor, as binn launch's) to which the world writes the line "
                 "'ended' when the run has ended, before it publishes binn/world/summary: a robot that exits after that "
                 "exits after the run's end, also where summary.json cannot be written")
      ->check([](const std::string& s) {
        int fd = -1;
        return CLI::detail::lexical_cast(s, fd) && fd >= 0 && fcntl(fd, F_GETFD) != -1 ? std::string()
                                                                                         : s + ": not an open file descriptor";
      });
  return binn::service::service_main(app, argc, argv, [&] {
    const binn::scenario::Scenario sc = binn::scenario::load_scenario(scenario);
    if (binn::dds::use_security_option(security, binn::dds::Identity::world()))
      spdlog::info("world: DDS Security: joining as world with the credentials in {}", binn::dds::security_in_use()->dir.string());
    const auto n = static_cast<double>(sc.robots.size());
    binn::world::WorldOptions o;
    o.domain = domain;
    o.profile = profile;
    o.out_dir = out;
    o.late_timeout = late > 0 ? late : 2.0 + 0.05 * n;
    o.real_time = real_time;
    o.ready_wait = ready_wait > 0 ? ready_wait : 30.0 + 1.5 * n;
    o.observers = observers;
    o.exclusive_wait = exclusive_wait;
    o.end_fd = end_fd;
    o.run_id = run_id_text.empty() ? binn::dds::random_run_id() : std::stoull(run_id_text, nullptr, 16);
    return binn::world::run_world(sc, o);
  });
}
