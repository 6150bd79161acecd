#include "pomdp_rl/robot/urdf.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace robot {
namespace {

// a * b: b's frame given in a's, expressed in a's parent.
Pose compose(const Pose& a, const Pose& b) {
  Pose r;
  double moved[3];
  mju_rotVecQuat(moved, b.pos, a.quat);
  for (int i = 0; i < 3; ++i) r.pos[i] = a.pos[i] + moved[i];
  mju_mulQuat(r.quat, a.quat, b.quat);
  mju_normalize4(r.quat);
  return r;
}

Pose translation(double x, double y, double z) {
  Pose p;
  p.pos[0] = x, p.pos[1] = y, p.pos[2] = z;
  return p;
}

Pose rotation(const double axis[3], double angle) {
  Pose p;
  mju_axisAngle2Quat(p.quat, axis, angle);
  return p;
}

Pose pose_of(const mjtNum* pos, const mjtNum* quat) {
  Pose p;
  mju_copy3(p.pos, pos);
  mju_copy4(p.quat, quat);
  mju_normalize4(p.quat);
  return p;
}

// URDF's rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a quaternion.
void rpy_of(const double q[4], double rpy[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z), r20 = 2 * (x * z - w * y);
  const double r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
  const double r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - w * x);
  const double c = std::sqrt(r00 * r00 + r10 * r10);
  rpy[1] = std::atan2(-r20, c);
  if (c > 1e-9) {
    rpy[0] = std::atan2(r21, r22);
    rpy[2] = std::atan2(r10, r00);
  } else {  // pitch at +-90 degrees: roll and yaw turn about one axis; all in roll
    rpy[0] = std::atan2(-r12, r11);
    rpy[2] = 0;
  }
}

std::string name_of(const mjModel* m, int type, int id, const std::string& fallback) {
  const char* name = mj_id2name(m, type, id);
  return name && *name ? name : fallback + std::to_string(id);
}

// The largest torque or force an actuator on joint j applies (0: none drives it).
double joint_effort(const mjModel* m, int j) {
  double effort = 0;
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j) continue;
    const double bound = m->actuator_ctrllimited[a]
                             ? std::max(std::abs(m->actuator_ctrlrange[2 * a]), std::abs(m->actuator_ctrlrange[2 * a + 1]))
                             : 1.0;
    effort = std::max(effort, std::abs(m->actuator_gear[6 * a]) * bound);
  }
  return effort;
}

// The visuals of a geom; URDF has boxes, spheres and cylinders (and meshes).
void add_visuals(const mjModel* m, int g, UrdfLink& link) {
  UrdfVisual v;
  v.name = name_of(m, mjOBJ_GEOM, g, "geom");
  v.origin = pose_of(m->geom_pos + 3 * g, m->geom_quat + 4 * g);
  for (int i = 0; i < 4; ++i) v.rgba[i] = m->geom_rgba[4 * g + i];
  const mjtNum* size = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      v.shape = "sphere", v.size[0] = size[0];
      link.visuals.push_back(v);
      return;
    case mjGEOM_ELLIPSOID:  // no ellipsoid in URDF: the sphere of its largest semi-axis
      v.shape = "sphere", v.size[0] = std::max({size[0], size[1], size[2]});
      link.visuals.push_back(v);
      return;
    case mjGEOM_BOX:
      v.shape = "box";
      for (int i = 0; i < 3; ++i) v.size[i] = 2 * size[i];
      link.visuals.push_back(v);
      return;
    case mjGEOM_CYLINDER:
      v.shape = "cylinder", v.size[0] = size[0], v.size[1] = 2 * size[1];
      link.visuals.push_back(v);
      return;
    case mjGEOM_CAPSULE: {  // a cylinder and a sphere at each end, along the geom's z
      UrdfVisual body = v;
      body.shape = "cylinder", body.size[0] = size[0], body.size[1] = 2 * size[1];
      link.visuals.push_back(body);
      for (int end : {-1, 1}) {
        UrdfVisual cap = v;
        cap.name = v.name + (end < 0 ? "_cap0" : "_cap1");
        cap.shape = "sphere", cap.size[0] = size[0];
        cap.origin = compose(v.origin, translation(0, 0, end * size[1]));
        link.visuals.push_back(cap);
      }
      return;
    }
    default:  // planes (the floor) and meshes are not the robot's visuals here
      return;
  }
}

// A link with a name and nothing else: the world, or one that a body's joints add between bodies.
UrdfLink bare_link(const std::string& name) {
  UrdfLink link;
  link.name = name;
  return link;
}

}  // namespace

UrdfRobot urdf_of(const mjModel* m, const std::string& name) {
  UrdfRobot robot;
  robot.name = name;
  robot.links.push_back(bare_link("world"));
  for (int b = 1; b < m->nbody; ++b) {
    UrdfLink link;
    link.name = name_of(m, mjOBJ_BODY, b, "body");
    link.has_inertial = true;
    link.mass = m->body_mass[b];
    link.inertial_origin = pose_of(m->body_ipos + 3 * b, m->body_iquat + 4 * b);
    for (int i = 0; i < 3; ++i) link.inertia[i] = m->body_inertia[3 * b + i];
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] == b) add_visuals(m, g, link);

    const std::string parent = m->body_parentid[b] == 0 ? "world" : name_of(m, mjOBJ_BODY, m->body_parentid[b], "body");
    const Pose offset = pose_of(m->body_pos + 3 * b, m->body_quat + 4 * b);
    const int first = m->body_jntadr[b], count = m->body_jntnum[b];
    if (count == 0) {
      UrdfJoint fixed;
      fixed.name = link.name + "_fixed", fixed.type = "fixed", fixed.parent = parent, fixed.child = link.name;
      fixed.origin = offset;
      robot.joints.push_back(fixed);
    }
    // The frame the next joint's origin is given in, relative to the last link of the chain, and
    // that link.
    Pose pending = offset;
    std::string from = parent;
    for (int j = first; j < first + count; ++j) {
      const std::string joint_name = name_of(m, mjOBJ_JOINT, j, "joint");
      UrdfJoint joint;
      joint.name = joint_name, joint.parent = from, joint.qpos_address = m->jnt_qposadr[j];
      const int type = m->jnt_type[j];
      if (type == mjJNT_BALL)
        throw std::invalid_argument("model: joint '" + joint_name + "' of body '" + link.name +
                                    "' is a ball joint, which URDF cannot express (it has no spherical joint); "
                                    "no URDF is made for this model");
      if (type == mjJNT_FREE) {
        if (count != 1 || m->body_parentid[b] != 0)
          throw std::invalid_argument("model: free joint '" + joint_name + "' must be its body's only joint, on a child of the world");
        joint.type = "floating", joint.child = link.name;  // the body's pose is its qpos, in the world
        robot.joints.push_back(joint);
        from = link.name;
        pending = Pose();
        continue;
      }
      const mjtNum* anchor = m->jnt_pos + 3 * j;
      const mjtNum* axis = m->jnt_axis + 3 * j;
      mju_copy3(joint.axis, axis);
      const double ref = m->qpos0[m->jnt_qposadr[j]];  // the value at which the body is at `offset`
      // origin * motion(q) = pending * Trans(anchor) * motion(q - ref)
      Pose origin = compose(pending, translation(anchor[0], anchor[1], anchor[2]));
      if (type == mjJNT_HINGE) {
        origin = compose(origin, rotation(axis, -ref));
        joint.type = m->jnt_limited[j] ? "revolute" : "continuous";
      } else {
        origin = compose(origin, translation(-ref * axis[0], -ref * axis[1], -ref * axis[2]));
        joint.type = "prismatic";
      }
      joint.origin = origin;
      joint.limited = m->jnt_limited[j];
      joint.lower = m->jnt_range[2 * j], joint.upper = m->jnt_range[2 * j + 1];
      joint.effort = joint_effort(m, j);
      const bool last = j == first + count - 1;
      const bool at_origin = anchor[0] == 0 && anchor[1] == 0 && anchor[2] == 0;
      joint.child = last && at_origin ? link.name : joint_name + "_link";
      robot.joints.push_back(joint);
      if (joint.child != link.name) robot.links.push_back(bare_link(joint.child));
      from = joint.child;
      pending = translation(-anchor[0], -anchor[1], -anchor[2]);  // back from the anchor to the body's origin
      if (last && !at_origin) {
        UrdfJoint back;
        back.name = joint_name + "_anchor", back.type = "fixed", back.parent = from, back.child = link.name;
        back.origin = pending;
        robot.joints.push_back(back);
      }
    }
    robot.links.push_back(link);
  }
  return robot;
}

std::vector<Pose> joint_poses(const UrdfRobot& robot, const double* qpos) {
  std::vector<Pose> poses;
  poses.reserve(robot.joints.size());
  for (const UrdfJoint& j : robot.joints) {
    if (j.type == "fixed") {
      poses.push_back(j.origin);
    } else if (j.type == "floating") {
      poses.push_back(pose_of(qpos + j.qpos_address, qpos + j.qpos_address + 3));
    } else if (j.type == "prismatic") {
      const double q = qpos[j.qpos_address];
      poses.push_back(compose(j.origin, translation(q * j.axis[0], q * j.axis[1], q * j.axis[2])));
    } else {
      poses.push_back(compose(j.origin, rotation(j.axis, qpos[j.qpos_address])));
    }
  }
  return poses;
}

namespace {

void write_origin(std::ostream& out, const Pose& p, const char* indent) {
  double rpy[3];
  rpy_of(p.quat, rpy);
  out << indent << "<origin xyz=\"" << p.pos[0] << " " << p.pos[1] << " " << p.pos[2] << "\" rpy=\"" << rpy[0] << " "
      << rpy[1] << " " << rpy[2] << "\"/>\n";
}

}  // namespace

std::string urdf_xml(const UrdfRobot& robot) {
  std::ostringstream out;
  out << std::setprecision(17);
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- Generated by pomdp_rl (rosrun pomdp_rl urdf) from the MuJoCo model: a link per body, the joints\n"
      << "     that move it in the model's order; links named <joint>_link carry a joint to its anchor. -->\n"
      << "<robot name=\"" << robot.name << "\">\n";
  // A floating root (a free joint) is the odometry's to place, as on a mobile robot: the URDF's
  // root is then the body itself, and "world" and the floating joint stay out of it (a
  // robot_state_publisher would otherwise publish world -> root as fixed).
  bool world_used = false;
  for (const UrdfJoint& j : robot.joints) world_used = world_used || (j.parent == "world" && j.type != "floating");
  for (const UrdfLink& link : robot.links) {
    if (link.name == "world" && !world_used) continue;
    out << "  <link name=\"" << link.name << "\">\n";
    if (link.has_inertial) {
      out << "    <inertial>\n";
      write_origin(out, link.inertial_origin, "      ");
      out << "      <mass value=\"" << link.mass << "\"/>\n"
          << "      <inertia ixx=\"" << link.inertia[0] << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << link.inertia[1]
          << "\" iyz=\"0\" izz=\"" << link.inertia[2] << "\"/>\n"
          << "    </inertial>\n";
    }
    for (const UrdfVisual& v : link.visuals) {
      out << "    <visual name=\"" << v.name << "\">\n";
      write_origin(out, v.origin, "      ");
      out << "      <geometry>";
      if (v.shape == "box") out << "<box size=\"" << v.size[0] << " " << v.size[1] << " " << v.size[2] << "\"/>";
      else if (v.shape == "sphere") out << "<sphere radius=\"" << v.size[0] << "\"/>";
      else out << "<cylinder radius=\"" << v.size[0] << "\" length=\"" << v.size[1] << "\"/>";
      out << "</geometry>\n"
          << "      <material name=\"" << v.name << "_color\"><color rgba=\"" << v.rgba[0] << " " << v.rgba[1] << " "
          << v.rgba[2] << " " << v.rgba[3] << "\"/></material>\n"
          << "    </visual>\n";
    }
    out << "  </link>\n";
  }
  for (const UrdfJoint& j : robot.joints) {
    if (j.type == "floating") continue;
    out << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
        << "    <parent link=\"" << j.parent << "\"/>\n"
        << "    <child link=\"" << j.child << "\"/>\n";
    write_origin(out, j.origin, "    ");
    if (j.type == "revolute" || j.type == "continuous" || j.type == "prismatic") {
      out << "    <axis xyz=\"" << j.axis[0] << " " << j.axis[1] << " " << j.axis[2] << "\"/>\n";
      // MuJoCo has no velocity limit; an unlimited slide gets bounds no robot reaches.
      const double lower = j.limited ? j.lower : -1e9, upper = j.limited ? j.upper : 1e9;
      if (j.type == "continuous")
        out << "    <limit effort=\"" << j.effort << "\" velocity=\"1e9\"/>\n";
      else
        out << "    <limit lower=\"" << lower << "\" upper=\"" << upper << "\" effort=\"" << j.effort
            << "\" velocity=\"1e9\"/>\n";
    }
    out << "  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

}  // namespace robot
}  // namespace pomdp_rl
