#include "pomdp_rl/tasks/urdf_model.h"

#include <tinyxml2.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"

namespace pomdp_rl {
namespace tasks {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

std::string printed(const XMLDocument& document) {
  tinyxml2::XMLPrinter printer;
  document.Print(&printer);
  return printer.CStr();
}

XMLElement* child(XMLDocument& document, XMLElement* parent, const char* name, bool first = false) {
  if (XMLElement* existing = parent->FirstChildElement(name)) return existing;
  XMLElement* element = document.NewElement(name);
  if (first) parent->InsertFirstChild(element);
  else parent->InsertEndChild(element);
  return element;
}

std::string numbers(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : " ") + base::shortest_text(v);
  return text;
}

// The URDF as MuJoCo's import reads it: every link a body (the root too, so that a root joint can
// go into it), collision geometry only, meshes found beside the file.
std::string prepared_urdf(const std::string& path, const std::string& field) {
  XMLDocument urdf;
  if (urdf.Parse(base::read_file(path, field).c_str()) != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument(field + ": '" + path + "' is not XML: " + std::string(urdf.ErrorStr()));
  XMLElement* robot = urdf.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    throw std::invalid_argument(field + ": '" + path + "' is not a URDF file (its root element is not <robot>)");
  // MuJoCo's import takes these joint types (planar as two slides and a hinge, floating as a free
  // joint at the root only) and fails on others without a message.
  static const std::vector<std::string> types = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
  for (XMLElement* joint = robot->FirstChildElement("joint"); joint; joint = joint->NextSiblingElement("joint")) {
    const char* type = joint->Attribute("type");
    const char* name = joint->Attribute("name");
    if (!type || std::find(types.begin(), types.end(), type) == types.end())
      throw std::invalid_argument(field + ": '" + path + "': joint '" + (name ? name : "") + "' has type '" +
                                  (type ? type : "") + "', which MuJoCo cannot take (allowed: " + base::joined(types) + ")");
  }
  XMLElement* compiler = child(urdf, child(urdf, robot, "mujoco", true), "compiler");
  compiler->SetAttribute("fusestatic", "false");
  compiler->SetAttribute("discardvisual", "true");
  compiler->SetAttribute("strippath", "false");
  if (!compiler->Attribute("meshdir"))
    compiler->SetAttribute("meshdir", (fs::absolute(path).parent_path().string() + "/").c_str());
  return printed(urdf);
}

// The MJCF that MuJoCo writes for a loaded model (mj_saveLastXML writes a file only).
std::string mjcf_of(const mjModel* model, const std::string& path, const std::string& field) {
  std::string scratch = (fs::temp_directory_path() / "pomdp_rl_urdf_XXXXXX").string();
  const int fd = mkstemp(scratch.data());
  if (fd < 0) throw std::runtime_error("cannot make a scratch file for " + path);
  ::close(fd);
  char error[1024] = "";
  const int saved = mj_saveLastXML(scratch.c_str(), model, error, sizeof(error));
  std::ifstream in(scratch);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(scratch);
  if (!saved) throw std::invalid_argument(field + ": '" + path + "': MuJoCo cannot write it as MJCF: " + error);
  return text;
}

}  // namespace

std::string urdf_as_mjcf(const std::string& path, const UrdfAdditions& additions, const std::string& field) {
  const ModelPtr imported = load_model_text(prepared_urdf(path, field), "robot.urdf", path, field);
  XMLDocument mjcf;
  mjcf.Parse(mjcf_of(imported.get(), path, field).c_str());
  XMLElement* mujoco = mjcf.RootElement();
  XMLElement* world = mujoco->FirstChildElement("worldbody");
  XMLElement* root = world ? world->FirstChildElement("body") : nullptr;
  if (!root) throw std::invalid_argument(field + ": '" + path + "' has no link");
  root->SetAttribute("pos", numbers(additions.position).c_str());

  // The root joint, first in the root body: its coordinates lead qpos, as in the package's robots.
  const auto joint = [&](const char* name, const char* type, const char* axis) {
    XMLElement* j = mjcf.NewElement("joint");
    j->SetAttribute("name", name);
    j->SetAttribute("type", type);
    j->SetAttribute("axis", axis);
    j->SetAttribute("limited", "false");
    return j;
  };
  if (additions.root == UrdfAdditions::Root::kFree) {
    XMLElement* free = mjcf.NewElement("freejoint");
    free->SetAttribute("name", "root");
    root->InsertFirstChild(free);
  } else if (additions.root == UrdfAdditions::Root::kPlanar) {
    XMLElement* x = joint("rootx", "slide", "1 0 0");
    root->InsertFirstChild(x);
    XMLElement* z = joint("rootz", "slide", "0 0 1");
    root->InsertAfterChild(x, z);
    root->InsertAfterChild(z, joint("rooty", "hinge", "0 1 0"));
  }
  if (additions.floor) {
    XMLElement* floor = mjcf.NewElement("geom");
    floor->SetAttribute("name", "floor");
    floor->SetAttribute("type", "plane");
    floor->SetAttribute("size", "50 50 0.1");
    world->InsertFirstChild(floor);
  }
  XMLElement* option = child(mjcf, mujoco, "option", true);
  option->SetAttribute("timestep", base::shortest_text(additions.timestep).c_str());

  XMLElement* actuators = child(mjcf, mujoco, "actuator");
  for (std::size_t i = 0; i < additions.actuators.size(); ++i) {
    const UrdfActuator& a = additions.actuators[i];
    if (mj_name2id(imported.get(), mjOBJ_JOINT, a.joint.c_str()) < 0) {
      std::vector<std::string> names;
      for (int j = 0; j < imported->njnt; ++j) names.push_back(mj_id2name(imported.get(), mjOBJ_JOINT, j));
      throw std::invalid_argument("urdf.actuators[" + std::to_string(i) + "].joint: '" + path +
                                  "' has no moving joint '" + a.joint + "' (allowed: " + base::joined(names) + ")");
    }
    XMLElement* motor = mjcf.NewElement("motor");
    motor->SetAttribute("name", a.joint.c_str());
    motor->SetAttribute("joint", a.joint.c_str());
    motor->SetAttribute("gear", base::shortest_text(a.gear).c_str());
    motor->SetAttribute("ctrllimited", "true");
    motor->SetAttribute("ctrlrange", numbers({a.ctrl_low, a.ctrl_high}).c_str());
    actuators->InsertEndChild(motor);
  }
  return printed(mjcf);
}

ModelPtr load_urdf_model(const std::string& path, const UrdfAdditions& additions, const std::string& field) {
  return load_model_text(urdf_as_mjcf(path, additions, field), "robot.xml", path, field);
}

}  // namespace tasks
}  // namespace pomdp_rl
