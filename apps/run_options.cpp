#include "run_options.hpp"

#include "common/robot_config.hpp"

namespace edgetrack::apps {

void add_robot_options(CLI::App& cmd, RunOptions& o) {
  cmd.add_option("--robot", o.robot, "Robot kind: skid | car | 4ws")
      ->check(CLI::IsMember({"skid", "car", "4ws"}))
      ->capture_default_str();
  cmd.add_option("--config", o.config, "Perception YAML (see config/perception.yaml)")->check(CLI::ExistingFile);
  cmd.add_option("--robot-config", o.robot_config, "Robot YAML (missing fields: the preset's values)")
      ->check(CLI::ExistingFile);
}

void add_view_options(CLI::App& cmd, RunOptions& o) {
  cmd.add_flag("--no-window", o.no_window, "Never open a window");
  cmd.add_flag("--no-video", o.no_video, "Do not write run.mp4 (faster)");
  cmd.add_option("--snapshot-every", o.snapshot_every, "Also write every K-th frame as DIR/frames/frame_NNNNNN.png");
  cmd.add_option("--out", o.out, "Output directory")->required();
}

data::RobotModel robot_model(const RunOptions& o) {
  const control::RobotKind kind = robot_kind_from_string(o.robot);
  return o.robot_config.empty() ? data::robot_preset(kind) : load_robot_config(o.robot_config, kind);
}

ViewOutputConfig view_output_config(const RunOptions& o, const std::string& window_title, double fps) {
  ViewOutputConfig vc;
  vc.video_path = o.no_video ? "" : o.out + "/run.mp4";
  vc.window = !o.no_window && display_available();
  vc.window_title = window_title;
  vc.snapshot_dir = o.out + "/frames";
  vc.snapshot_every = o.snapshot_every;
  vc.fps = fps;
  return vc;
}

}  // namespace edgetrack::apps
