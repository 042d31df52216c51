// edgetrack command line: one subcommand per use (see --help).
#include <exception>

#include <CLI/CLI.hpp>
#include <pcl/console/print.h>
#include <spdlog/spdlog.h>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "edgetrack: follow a tree row, hedge or wall seen by a LiDAR at a chosen distance\n"
      "(skid-steer, car-like and 4WS robots; Deremetz et al. 2019 control framework)."};
  // PCL's own console chatter (e.g. "not enough inliers to refine") is not for users.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Help for every subcommand");
  edgetrack::apps::register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
