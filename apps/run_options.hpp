#pragma once
// The options `follow` and `replay` share: the robot and its files, and the
// bird's-eye view's outputs. One registration, so the two commands spell and
// explain them alike.
#include <string>

#include <CLI/CLI.hpp>

#include "common/edge_view.hpp"
#include "edgetrack/data/robot_presets.hpp"

namespace edgetrack::apps {

struct RunOptions {
  std::string robot = "4ws";
  std::string config;        // perception YAML
  std::string robot_config;  // robot YAML
  bool no_window = false;
  bool no_video = false;
  int snapshot_every = 0;  // also write every K-th view frame as PNG
  std::string out;
};

// --robot, --config, --robot-config
void add_robot_options(CLI::App& cmd, RunOptions& o);
// --no-window, --no-video, --snapshot-every, --out (required)
void add_view_options(CLI::App& cmd, RunOptions& o);

// The preset of --robot, or --robot-config's file over it.
data::RobotModel robot_model(const RunOptions& o);
ViewOutputConfig view_output_config(const RunOptions& o, const std::string& window_title, double fps);

}  // namespace edgetrack::apps
