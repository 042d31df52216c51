#pragma once
#include <CLI/CLI.hpp>

namespace edgetrack::apps {

// Each subcommand lives in its own cmd_*.cpp and registers itself here.
void register_control_sim(CLI::App& app);
void register_generate(CLI::App& app);
void register_view(CLI::App& app);
void register_robot_config(CLI::App& app);
void register_scan2edge(CLI::App& app);
void register_follow(CLI::App& app);
void register_replay(CLI::App& app);
void register_bench(CLI::App& app);
void register_import(CLI::App& app);
void register_regress(CLI::App& app);

inline void register_commands(CLI::App& app) {
  register_control_sim(app);
  register_robot_config(app);
  register_generate(app);
  register_view(app);
  register_scan2edge(app);
  register_follow(app);
  register_replay(app);
  register_bench(app);
  register_import(app);
  register_regress(app);
}

}  // namespace edgetrack::apps
