// Forward kinematics of a URDF (parsed with urdfdom): world poses of every link from joint
// positions. The ROS node uses it for the URDF's dummy links (which MuJoCo has no bodies for),
// the tests use it to check models/walker.urdf against models/walker.xml. No ROS.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace prospec::sim {

struct LinkPose {
  std::string name;
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{1, 0, 0, 0};  // w x y z, in the root link's frame
};

struct UrdfJoint {
  std::string name, type;  // type: revolute | continuous | prismatic | fixed | ...
  std::string parent_link, child_link;
  std::array<double, 3> axis{};
  double lower = 0, upper = 0;  // limits (0, 0 when the joint has none)
  double effort = 0;
};

struct UrdfLink {
  std::string name;
  double mass = 0;  // 0 without an inertial element
  std::array<double, 3> inertia_diagonal{};
};

class UrdfKinematics {
 public:
  // Throw std::invalid_argument with urdfdom's complaint when the file or text is not a valid URDF.
  static UrdfKinematics from_file(const std::string& path);
  static UrdfKinematics from_string(const std::string& xml);
  ~UrdfKinematics();
  UrdfKinematics(UrdfKinematics&&) noexcept;
  UrdfKinematics& operator=(UrdfKinematics&&) noexcept;

  const std::string& robot_name() const;
  const std::string& root_link() const;
  const std::vector<UrdfLink>& links() const;  // root first, parents before children
  const std::vector<UrdfJoint>& joints() const;

  // Pose of every link but the root. Joints absent from `positions` stand at 0.
  std::vector<LinkPose> link_poses(const std::map<std::string, double>& positions) const;

 private:
  struct Impl;
  explicit UrdfKinematics(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace prospec::sim
