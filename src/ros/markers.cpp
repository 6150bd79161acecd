#include "pomdp_rl/ros/markers.h"

namespace pomdp_rl {
namespace ros_graph {

visualization_msgs::MarkerArray::Ptr geom_markers(const mjModel* m, const mjData* d, const ros::Time& stamp,
                                                  const MarkerStyle& style) {
  visualization_msgs::MarkerArray::Ptr markers(new visualization_msgs::MarkerArray);
  int next_id = 0;
  auto add = [&](int type, const double* pos, const double* quat, double sx, double sy, double sz, const float* rgba,
                 bool keep = true) {
    const int id = next_id++;
    if (!keep) return;
    if (style.recolour) rgba = style.rgba;
    visualization_msgs::Marker marker;
    marker.header.stamp = stamp;
    marker.header.frame_id = style.frame_id;
    marker.ns = style.ns;
    marker.id = id;
    marker.type = type;
    marker.action = visualization_msgs::Marker::ADD;
    marker.pose.position.x = pos[0] + style.offset[0];
    marker.pose.position.y = pos[1] + style.offset[1];
    marker.pose.position.z = pos[2] + style.offset[2];
    marker.pose.orientation.w = quat[0];
    marker.pose.orientation.x = quat[1];
    marker.pose.orientation.y = quat[2];
    marker.pose.orientation.z = quat[3];
    marker.scale.x = sx;
    marker.scale.y = sy;
    marker.scale.z = sz;
    marker.color.r = rgba[0];
    marker.color.g = rgba[1];
    marker.color.b = rgba[2];
    marker.color.a = rgba[3] > 0 ? rgba[3] : 1.0f;
    markers->markers.push_back(marker);
  };
  for (int g = 0; g < m->ngeom; ++g) {
    const double* size = m->geom_size + 3 * g;
    const double* pos = d->geom_xpos + 3 * g;
    const float* rgba = m->geom_rgba + 4 * g;
    double quat[4];
    mju_mat2Quat(quat, d->geom_xmat + 9 * g);
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE: {
        const float floor[4] = {0.55f, 0.6f, 0.65f, 1.0f};
        const double extent = size[0] > 0 ? 2 * size[0] : 40.0;
        const double below[3] = {pos[0], pos[1], pos[2] - 0.005};
        add(visualization_msgs::Marker::CUBE, below, quat, extent, size[1] > 0 ? 2 * size[1] : 40.0, 0.01, floor,
            style.floor);
        break;
      }
      case mjGEOM_SPHERE:
        add(visualization_msgs::Marker::SPHERE, pos, quat, 2 * size[0], 2 * size[0], 2 * size[0], rgba);
        break;
      case mjGEOM_ELLIPSOID:
        add(visualization_msgs::Marker::SPHERE, pos, quat, 2 * size[0], 2 * size[1], 2 * size[2], rgba);
        break;
      case mjGEOM_BOX:
        add(visualization_msgs::Marker::CUBE, pos, quat, 2 * size[0], 2 * size[1], 2 * size[2], rgba);
        break;
      case mjGEOM_CYLINDER:
        add(visualization_msgs::Marker::CYLINDER, pos, quat, 2 * size[0], 2 * size[0], 2 * size[1], rgba);
        break;
      case mjGEOM_CAPSULE: {  // rviz has no capsule: a cylinder and a sphere at each end
        add(visualization_msgs::Marker::CYLINDER, pos, quat, 2 * size[0], 2 * size[0], 2 * size[1], rgba);
        const double* axis = d->geom_xmat + 9 * g;  // the local z axis is the third column
        for (int end : {-1, 1}) {
          const double cap[3] = {pos[0] + end * size[1] * axis[2], pos[1] + end * size[1] * axis[5],
                                 pos[2] + end * size[1] * axis[8]};
          add(visualization_msgs::Marker::SPHERE, cap, quat, 2 * size[0], 2 * size[0], 2 * size[0], rgba);
        }
        break;
      }
      default:
        break;  // meshes and height fields: none in the package's models
    }
  }
  return markers;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
