#include "prospec/sim/urdf_kinematics.h"

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace prospec::sim {
namespace {

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
  return t;
}

// The motion a 1-dof joint adds at position q (fixed and unsupported types add none).
Eigen::Isometry3d joint_motion(const urdf::Joint& joint, double q) {
  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS)
    t.rotate(Eigen::AngleAxisd(q, axis.normalized()));
  else if (joint.type == urdf::Joint::PRISMATIC)
    t.translate(q * axis);
  return t;
}

}  // namespace

struct UrdfKinematics::Impl {
  urdf::ModelInterfaceSharedPtr model;
  std::string root;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
  std::vector<urdf::LinkConstSharedPtr> order;  // parents before children, root first

  void index() {
    root = model->getRoot()->name;
    order.push_back(model->getRoot());
    for (size_t i = 0; i < order.size(); ++i)  // breadth first: parents before children
      for (const auto& child : order[i]->child_links) order.push_back(child);
    for (const auto& link : order) {
      UrdfLink l;
      l.name = link->name;
      if (link->inertial) {
        l.mass = link->inertial->mass;
        l.inertia_diagonal = {link->inertial->ixx, link->inertial->iyy, link->inertial->izz};
      }
      links.push_back(l);
      const auto& j = link->parent_joint;
      if (!j) continue;
      UrdfJoint info;
      info.name = j->name;
      info.type = joint_type_name(j->type);
      info.parent_link = j->parent_link_name;
      info.child_link = j->child_link_name;
      info.axis = {j->axis.x, j->axis.y, j->axis.z};
      if (j->limits) {
        info.lower = j->limits->lower;
        info.upper = j->limits->upper;
        info.effort = j->limits->effort;
      }
      joints.push_back(info);
    }
  }
};

UrdfKinematics::UrdfKinematics(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UrdfKinematics::~UrdfKinematics() = default;
UrdfKinematics::UrdfKinematics(UrdfKinematics&&) noexcept = default;
UrdfKinematics& UrdfKinematics::operator=(UrdfKinematics&&) noexcept = default;

UrdfKinematics UrdfKinematics::from_string(const std::string& xml) {
  auto impl = std::make_unique<Impl>();
  try {
    impl->model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("invalid URDF: ") + e.what());
  }
  if (!impl->model || !impl->model->getRoot())
    throw std::invalid_argument("invalid URDF (urdfdom rejected it; see its console output)");
  impl->index();
  return UrdfKinematics(std::move(impl));
}

UrdfKinematics UrdfKinematics::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read URDF file " + path);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return from_string(text.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

const std::string& UrdfKinematics::robot_name() const { return impl_->model->getName(); }
const std::string& UrdfKinematics::root_link() const { return impl_->root; }
const std::vector<UrdfLink>& UrdfKinematics::links() const { return impl_->links; }
const std::vector<UrdfJoint>& UrdfKinematics::joints() const { return impl_->joints; }

std::vector<LinkPose> UrdfKinematics::link_poses(
    const std::map<std::string, double>& positions) const {
  std::map<std::string, Eigen::Isometry3d> world;
  world[impl_->root] = Eigen::Isometry3d::Identity();
  std::vector<LinkPose> poses;
  for (size_t i = 1; i < impl_->order.size(); ++i) {
    const auto& link = impl_->order[i];
    const urdf::Joint& joint = *link->parent_joint;
    const auto q = positions.find(joint.name);
    const Eigen::Isometry3d pose = world.at(joint.parent_link_name) *
                                   to_eigen(joint.parent_to_joint_origin_transform) *
                                   joint_motion(joint, q == positions.end() ? 0.0 : q->second);
    world[link->name] = pose;
    const Eigen::Quaterniond r(pose.rotation());
    poses.push_back({link->name,
                     {pose.translation().x(), pose.translation().y(), pose.translation().z()},
                     {r.w(), r.x(), r.y(), r.z()}});
  }
  return poses;
}

}  // namespace prospec::sim
