// models/walker.urdf against models/walker.xml: names, limits, masses, and forward kinematics
// of the URDF equal to MuJoCo's body poses over random states.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "prospec/sim/environment.h"
#include "prospec/sim/urdf_kinematics.h"

namespace prospec::sim {
namespace {

const std::string kModels = std::string(PROSPEC_SOURCE_DIR) + "/models/";

struct Mjcf {
  mjModel* m = nullptr;
  Mjcf() {
    char error[1000] = "";
    m = mj_loadXML((kModels + "walker.xml").c_str(), nullptr, error, sizeof(error));
  }
  ~Mjcf() { mj_deleteModel(m); }
};

const UrdfJoint* find_joint(const UrdfKinematics& k, const std::string& name) {
  for (const auto& j : k.joints())
    if (j.name == name) return &j;
  return nullptr;
}

TEST(WalkerUrdf, LinksAndJointsMatchTheMjcf) {
  const auto urdf = UrdfKinematics::from_file(kModels + "walker.urdf");
  Mjcf mjcf;
  ASSERT_NE(mjcf.m, nullptr);
  const mjModel* m = mjcf.m;
  EXPECT_EQ(urdf.root_link(), "world");
  std::map<std::string, const UrdfLink*> links;
  for (const auto& l : urdf.links()) links[l.name] = &l;
  for (int b = 1; b < m->nbody; ++b) {
    const std::string name = mj_id2name(m, mjOBJ_BODY, b);
    ASSERT_TRUE(links.count(name)) << "URDF lacks link " << name;
    EXPECT_NEAR(links[name]->mass, m->body_mass[b], 1e-3) << name;
  }
  for (int j = 0; j < m->njnt; ++j) {
    const std::string name = mj_id2name(m, mjOBJ_JOINT, j);
    const UrdfJoint* u = find_joint(urdf, name);
    ASSERT_NE(u, nullptr) << "URDF lacks joint " << name;
    const bool hinge = m->jnt_type[j] == mjJNT_HINGE;
    if (!m->jnt_limited[j]) {
      EXPECT_EQ(u->type, hinge ? "continuous" : "prismatic") << name;
    } else {
      EXPECT_EQ(u->type, "revolute") << name;
      EXPECT_NEAR(u->lower, m->jnt_range[2 * j], 1e-6) << name;
      EXPECT_NEAR(u->upper, m->jnt_range[2 * j + 1], 1e-6) << name;
    }
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(u->axis[i], m->jnt_axis[3 * j + i]) << name;
  }
  // Actuated joints carry the motor's torque limit (gear * |ctrl| <= gear).
  for (int a = 0; a < m->nu; ++a) {
    const UrdfJoint* u = find_joint(urdf, mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]));
    ASSERT_NE(u, nullptr);
    EXPECT_DOUBLE_EQ(u->effort, m->actuator_gear[6 * a]);
  }
}

// The strongest check: for random walker states, the URDF's link frames are MuJoCo's body frames.
TEST(WalkerUrdf, ForwardKinematicsEqualsMujoco) {
  const auto urdf = UrdfKinematics::from_file(kModels + "walker.urdf");
  EnvironmentOptions o;
  o.render = false;
  Environment env(o);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    env.reset();
    auto state = env.physics_state();
    state[0] += offset(rng);  // move the base too
    state[1] += 3 * offset(rng);
    env.set_physics_state(state);
    std::map<std::string, double> q;
    for (const auto& j : env.joint_readings()) q[j.name] = j.position;
    std::map<std::string, LinkPose> fk;
    for (const auto& p : urdf.link_poses(q)) fk[p.name] = p;
    for (const auto& body : env.body_poses()) {
      ASSERT_TRUE(fk.count(body.name));
      const LinkPose& p = fk[body.name];
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.position[i], body.position[i], 1e-9) << body.name;
      double dot = 0;  // q and -q are the same rotation
      for (int i = 0; i < 4; ++i) dot += p.quaternion[i] * body.quaternion[i];
      EXPECT_NEAR(std::abs(dot), 1.0, 1e-9) << body.name;
    }
  }
}

TEST(WalkerUrdf, InvalidUrdfIsRefusedWithAMessage) {
  EXPECT_THROW(UrdfKinematics::from_string("<robot name='x'><link name='a'/><joint/></robot>"),
               std::invalid_argument);
  EXPECT_THROW(UrdfKinematics::from_string("not xml"), std::invalid_argument);
  EXPECT_THROW(UrdfKinematics::from_file("/nonexistent.urdf"), std::invalid_argument);
}

}  // namespace
}  // namespace prospec::sim
