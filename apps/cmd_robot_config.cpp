// edgetrack robot-config: prints a robot preset (or a user's file completed
// with the preset's values) as a complete YAML file.
#include <iostream>

#include "commands.hpp"
#include "common/robot_config.hpp"

namespace edgetrack::apps {

void register_robot_config(CLI::App& app) {
  auto robot = std::make_shared<std::string>("4ws");
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "robot-config",
      "Print a complete robot configuration (YAML) to standard output: the preset of\n"
      "--robot, or --config FILE with every missing field filled from that preset.\n"
      "Example: edgetrack robot-config --robot skid > my_robot.yaml");
  cmd->add_option("--robot", *robot, "skid | car | 4ws")
      ->check(CLI::IsMember({"skid", "car", "4ws"}))
      ->capture_default_str();
  cmd->add_option("--config", *file, "A robot YAML file to complete and check")->check(CLI::ExistingFile);
  cmd->callback([robot, file]() {
    const auto kind = robot_kind_from_string(*robot);
    const data::RobotModel m = file->empty() ? data::robot_preset(kind) : load_robot_config(*file, kind);
    std::cout << to_yaml(m);
  });
}

}  // namespace edgetrack::apps
