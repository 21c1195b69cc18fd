#include "tools/experiment/protocol.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace bcnav::tools::experiment {

ProtocolTimes protocol_times(const std::string& name) {
  if (name == "paper") return {180, 180, 4};
  // default: sized to finish within 10 min for one variant and its baselines on a shared
  // 2-core machine (measured x2.2 simulated/wall over the whole experiment under load).
  if (name == "default") return {30, 30, 2};
  if (name == "smoke") return {4, 5, 1};
  throw std::invalid_argument("unknown protocol '" + name + "' (paper | default | smoke)");
}

std::string world_name(const std::string& name_or_path) {
  const std::filesystem::path p(name_or_path);
  if (p.has_extension() || name_or_path.find('/') != std::string::npos) return p.stem().string();
  return name_or_path;
}

std::string weights_after_cycle(const std::string& variant, std::uint64_t seed, int cycle) {
  return variant + "/seed" + std::to_string(seed) + "/weights/after_cycle" + std::to_string(cycle) +
         ".bcnw";
}

namespace {

std::string num(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// Seeds are derived, not drawn: the same options give the same runs. A test episode's seeds
// depend only on the experiment seed, the world and the episode - not on the variant - so the
// variants and the baselines drive exactly the same episodes (same spawn, same sensor noise).
std::uint64_t derived_seed(std::uint64_t seed, int key, int which) {
  return seed * 100000u + static_cast<std::uint64_t>(key) * 10u + static_cast<std::uint64_t>(which);
}

struct Common {
  const Config& c;
  std::string variant, cells, policy;
  std::uint64_t seed;
};

}  // namespace

LearnerPreset learner_preset(const std::string& name) {
  if (name == "paper") return {};
  if (name == "replay") {
    LearnerPreset p;
    p.net_args = {"--net", "conv", "--net-input", "64", "--ema", "0.998"};
    p.train_args = {"--replay",
                    "2000",
                    "--replay-rule",
                    "reservoir",
                    "--updates",
                    "2",
                    "--batch",
                    "32",
                    "--augment",
                    "flip=0.5,brightness=0.3,contrast=0.4,gamma=0.3,saturation=0.8,hue=0.5,"
                    "channel_shuffle=0.5,grayscale=0.1,noise=0.03"};
    p.camera_px = 64;
    p.replay_file = true;
    p.sampling = "sector-min";
    p.generated_train_worlds = 5;
    return p;
  }
  throw std::invalid_argument("unknown learner '" + name + "' (paper, replay)");
}

namespace {

PlannedRun make_run(const Common& k, const std::string& phase, int cycle, const std::string& world,
                    int spawn, int episode, double duration, int run_index, int seed_key) {
  PlannedRun r;
  analysis::RunEntry& e = r.entry;
  e.variant = k.variant;
  e.cells = k.cells;
  e.policy = k.policy;
  e.infer = k.c.infer;
  e.seed = k.seed;
  e.phase = phase;
  e.cycle = cycle;
  e.mode = phase == "test"                        ? "test"
           : cycle <= k.c.cycles - k.c.cnn_cycles ? "train-laser"
                                                  : "train-cnn";
  e.world = world_name(world);
  e.world_path = world;
  e.spawn = spawn;
  e.episode = episode;
  e.duration_s = duration;
  const std::string base = k.variant + "/seed" + std::to_string(k.seed) + "/" + phase + "/";
  const std::string name = phase == "train" ? "c" + std::to_string(cycle) + "-" + e.world
                                            : e.world + "-e" + std::to_string(episode);
  e.id = base + name;
  e.dir = e.id;
  if (k.c.record) e.recording = e.dir + "/run.mcap";
  e.event_log = e.dir + "/controller.csv";
  e.controller_stats = e.dir + "/controller.json";
  e.sim_stats = e.dir + "/sim.json";
  r.run_index = run_index;
  r.controller_seed = derived_seed(k.seed, seed_key, 1);
  r.sim_seed = derived_seed(k.seed, seed_key, 2);

  const std::string d = std::to_string(k.c.domain), dur = num(duration);
  r.controller_args = {
      "--hal",         "dds",       "--clock",    "lockstep",
      "--domain",      d,           "--duration", dur,
      "--cells",       k.cells,     "--sampling", k.c.sampling,
      "--mode",        e.mode,      "--policy",   k.policy,
      "--infer",       k.c.infer,   "--seed",     std::to_string(r.controller_seed),
      "--log",         e.event_log, "--stats",    e.controller_stats,
      "--print-every", "0"};
  // The recorder is a second reader of every sensor topic: the simulation holds tick 0 until
  // both are matched, so the recording starts at tick 0.
  r.sim_args = {"--world",     world,       "--spawn",       std::to_string(spawn),
                "--clock",     "lockstep",  "--domain",      d,
                "--duration",  dur,         "--min-readers", k.c.record ? "2" : "1",
                "--peer-wait", "60",        "--seed",        std::to_string(r.sim_seed),
                "--stats",     e.sim_stats, "--quiet"};
  if (k.c.record) r.record_args = {"-o", e.recording, "--domain", d};
  const LearnerPreset p = learner_preset(k.c.learner);
  // --learner-args override the preset's options of the same name ("--name value" pairs): an
  // option of the network's goes to every run of the variant, the others to training runs.
  const std::vector<std::string>& extra = k.c.learner_args;
  auto overridden = [&](const std::string& option) {
    return std::find(extra.begin(), extra.end(), option) != extra.end();
  };
  auto value_of = [&](const std::string& option) {
    const auto it = std::find(extra.begin(), extra.end(), option);
    return it + 1 < extra.end() ? *(it + 1) : std::string();
  };
  std::vector<std::string> net, train;
  for (std::size_t i = 0; i + 1 < p.net_args.size(); i += 2) {
    net.insert(net.end(), {p.net_args[i], overridden(p.net_args[i]) ? value_of(p.net_args[i])
                                                                    : p.net_args[i + 1]});
  }
  for (std::size_t i = 0; i + 1 < p.train_args.size(); i += 2) {
    if (!overridden(p.train_args[i]))
      train.insert(train.end(), {p.train_args[i], p.train_args[i + 1]});
  }
  for (std::size_t i = 0; i < extra.size(); ++i) {
    const bool of_net = std::find(net.begin(), net.end(), extra[i]) != net.end();
    if (of_net) {
      ++i;  // its value is already in `net`
    } else {
      train.push_back(extra[i]);
    }
  }
  r.controller_args.insert(r.controller_args.end(), net.begin(), net.end());
  if (phase == "train") {
    r.controller_args.insert(r.controller_args.end(), train.begin(), train.end());
    if (p.replay_file) {
      r.controller_args.insert(
          r.controller_args.end(),
          {"--replay-file", k.variant + "/seed" + std::to_string(k.seed) + "/replay.bin"});
    }
  }
  if (p.camera_px > 0) {
    // The simulation's camera renders what the network takes.
    const std::string px =
        overridden("--net-input") ? value_of("--net-input") : std::to_string(p.camera_px);
    r.sim_args.insert(r.sim_args.end(), {"--camera-width", px, "--camera-height", px});
  }
  if (!k.c.secure_dir.empty()) {
    // DDS-Security: each child authenticates as its role's identity of the one folder.
    for (auto* args : {&r.controller_args, &r.sim_args, &r.record_args}) {
      if (!args->empty()) args->insert(args->end(), {"--secure", k.c.secure_dir});
    }
  }
  return r;
}

}  // namespace

std::vector<PlannedRun> plan_runs(const Config& c,
                                  const std::function<int(const std::string&)>& spawn_count) {
  if (c.cycles < 1) throw std::invalid_argument("cycles must be at least 1");
  if (c.cnn_cycles < 0 || c.cnn_cycles > c.cycles)
    throw std::invalid_argument("cnn_cycles must be in 0..cycles");
  if (c.train_worlds.empty() && !c.cells.empty()) throw std::invalid_argument("no training worlds");
  std::vector<PlannedRun> runs;
  auto spawn_for = [&](const std::string& world, int i) {
    const int n = spawn_count(world);
    return n > 0 ? i % n : i;
  };
  auto add_tests = [&](const Common& k, int& index, const std::string& weights, int after) {
    for (std::size_t w = 0; w < c.test_worlds.size(); ++w) {
      for (int ep = 0; ep < c.times.episodes_per_world; ++ep) {
        PlannedRun r =
            make_run(k, "test", 0, c.test_worlds[w], spawn_for(c.test_worlds[w], ep), ep,
                     c.times.test_episode_s, index++, 10000 + static_cast<int>(w) * 100 + ep);
        r.depends_on = after;
        if (!weights.empty()) {
          r.entry.weights_in = weights;
          r.controller_args.insert(r.controller_args.end(), {"--weights", weights});
        }
        runs.push_back(std::move(r));
      }
    }
  };

  for (const auto& cells : c.cells) {
    for (const auto seed : c.seeds) {
      const Common k{c, cells, cells, c.policy, seed};
      int index = 0;
      std::string previous;   // the weights the next training run loads
      int previous_run = -1;  // and the run that saves them
      for (int cycle = 1; cycle <= c.cycles; ++cycle) {
        for (std::size_t w = 0; w < c.train_worlds.size(); ++w) {
          const std::string& world = c.train_worlds[w];
          // Each cycle starts from another spawn, so the cycles do not retrace each other.
          PlannedRun r = make_run(k, "train", cycle, world, spawn_for(world, cycle - 1), 0,
                                  c.times.segment_s, index, index);
          ++index;
          r.entry.weights_out = r.entry.dir + "/weights.bcnw";
          if (previous.empty()) {
            r.controller_args.insert(r.controller_args.end(), {"--net-seed", std::to_string(seed)});
          } else {
            r.entry.weights_in = previous;
            r.controller_args.insert(r.controller_args.end(), {"--weights", previous});
          }
          r.controller_args.insert(r.controller_args.end(),
                                   {"--save-weights", r.entry.weights_out, "--score-untrained"});
          previous = r.entry.weights_out;
          r.depends_on = previous_run;
          previous_run = static_cast<int>(runs.size());
          if (w + 1 == c.train_worlds.size())
            r.copy_weights_to = weights_after_cycle(cells, seed, cycle);
          runs.push_back(std::move(r));
        }
      }
      add_tests(k, index, weights_after_cycle(cells, seed, c.cycles), previous_run);
    }
  }
  if (c.baselines) {
    // The bounds: the laser drives (upper), or a policy that ignores perception (lower). Both
    // run the b8 controller with a fresh network, which they never use to drive.
    for (const std::string policy : {"laser", "blind"}) {
      for (const auto seed : c.seeds) {
        const Common k{c, policy, "b8", policy, seed};
        int index = 0;
        add_tests(k, index, "", -1);
      }
    }
  }
  return runs;
}

std::vector<double> critical_path_s(const std::vector<PlannedRun>& runs) {
  // A run depends only on an earlier one, so one pass from the back sees every dependent first.
  std::vector<double> after(runs.size(), 0.0);  // the longest chain waiting for run i
  std::vector<double> path(runs.size(), 0.0);
  for (std::size_t i = runs.size(); i-- > 0;) {
    path[i] = runs[i].entry.duration_s + after[i];
    const int dep = runs[i].depends_on;
    if (dep >= 0) {
      auto& a = after[static_cast<std::size_t>(dep)];
      a = std::max(a, path[i]);
    }
  }
  return path;
}

PlannedRun on_domain(PlannedRun run, int domain) {
  const std::string d = std::to_string(domain);
  for (auto* args : {&run.controller_args, &run.sim_args, &run.record_args}) {
    for (std::size_t i = 0; i + 1 < args->size(); ++i) {
      if ((*args)[i] == "--domain") (*args)[i + 1] = d;
    }
  }
  return run;
}

}  // namespace bcnav::tools::experiment
