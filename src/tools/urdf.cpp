// urdf: the URDF of a task's MuJoCo model (or of your own MJCF of the same robot), for
// robot_description: links with the bodies' masses and inertias and the geoms as visuals, the
// joints with their axes and limits (include/pomdp_rl/robot/urdf.h says how MuJoCo's joints map).
//
//   rosrun pomdp_rl urdf --task walker2d [--model my_walker.xml] [--out walker2d.urdf]
//
// Exit codes: 0 success, 2 bad input (an unknown task, a model of another robot, a joint URDF
// cannot express: named in the message), 1 any other failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "command_line.h"
#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/robot/urdf.h"
#include "pomdp_rl/tasks/tasks.h"

namespace robot = pomdp_rl::robot;
namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;

int main(int argc, char** argv) {
  std::string task = "hopper", model, out;
  CLI::App app{"Writes the URDF of a task's MuJoCo model (robot_description for robot_state_publisher and rviz)."};
  app.add_option("--task", task, "A registered task (" + base::joined(tasks::task_names()) + ") or a task file")
      ->check(pomdp_rl::tools::task_value())
      ->capture_default_str();
  app.add_option("--model", model, "Your own MJCF file of the same robot (default: the package's model)");
  app.add_option("--out", out, "The file to write (default: standard output)");
  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  return pomdp_rl::tools::run_tool([&] {
    if (!out.empty()) pomdp_rl::tools::check_output_file("out", out);
    const auto mujoco_task = tasks::make_task({task, model});  // names "task" or "model_path"
    const std::string xml = robot::urdf_xml(robot::urdf_of(mujoco_task->model(), mujoco_task->spec().name));
    if (out.empty()) {
      std::cout << xml;
      return 0;
    }
    pomdp_rl::base::replace_file(out, xml);
    std::fprintf(stderr, "%s: the URDF of %s\n", out.c_str(), task.c_str());
    return 0;
  });
}
