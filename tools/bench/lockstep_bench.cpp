// Lockstep real-time factor: simulated seconds per wall second for bcnav-sim's node (world,
// Simbody robot, laser, camera at 10 Hz, DDS) against a trivial controller that answers every
// tick at once. Both run in this process, over DDS on a domain of their own.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "sim_backend/node/sim_node.hpp"
#include "sim_backend/world/world_loader.hpp"
#include "tools/drive_script/lockstep_peer.hpp"

namespace {

void BM_LockstepRealTimeFactor(benchmark::State& state) {
  const double sim_seconds = 10.0;
  const int domain = 200 + static_cast<int>(getpid() % 30);
  double total_sim = 0.0;
  double total_wall = 0.0;
  for (auto _ : state) {
    bcnav::sim::SimConfig sc;
    sc.world = bcnav::sim::kDefaultWorld;
    bcnav::sim::Simulation sim(sc);
    bcnav::sim::NodeConfig nc;
    nc.domain = domain;
    nc.duration_s = sim_seconds;
    nc.print_every_s = 0.0;
    bcnav::sim::SimNode node(sim, nc);
    bcnav::tools::LockstepPeer peer({.domain = domain});
    std::atomic<bool> stop{false};
    bcnav::sim::NodeStats stats;
    std::thread sim_thread([&] { stats = node.run(stop); });
    bcnav::tools::TickSamples s;
    while (peer.next(s, std::chrono::seconds(5))) {
      peer.answer(s.tick.tick(), 0.5, 0.2);  // the trivial controller
      if (static_cast<double>(s.tick.header().stamp_ns()) * 1e-9 >= sim_seconds - 0.05) break;
    }
    sim_thread.join();
    total_sim += stats.sim_s;
    total_wall += stats.wall_s;
    state.SetIterationTime(stats.wall_s);
  }
  state.counters["realtime_factor"] = total_wall > 0 ? total_sim / total_wall : 0.0;
  state.counters["ticks_per_s"] = total_wall > 0 ? total_sim * 20.0 / total_wall : 0.0;
}
BENCHMARK(BM_LockstepRealTimeFactor)->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
