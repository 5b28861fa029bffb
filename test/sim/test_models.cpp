// The MJCF files against the DMC facts in reference/dmc_tasks.md, loaded with mj_loadXML.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <string>

namespace {

using ModelPtr = std::unique_ptr<mjModel, decltype(&mj_deleteModel)>;

ModelPtr load(const std::string& file) {
  const std::string path = std::string(PROSPEC_SOURCE_DIR) + "/models/" + file;
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  EXPECT_NE(m, nullptr) << error;
  return ModelPtr(m, mj_deleteModel);
}

double deg(double d) { return d * M_PI / 180; }

TEST(WalkerModel, SizesAndTiming) {
  auto m = load("walker.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nv, 9);
  EXPECT_EQ(m->nu, 6);
  EXPECT_EQ(m->nbody, 8);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.0025);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  const char* joints[] = {"rootz",       "rootx",    "rooty",     "right_hip", "right_knee",
                          "right_ankle", "left_hip", "left_knee", "left_ankle"};
  for (int j = 0; j < 9; ++j) EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_JOINT, j), joints[j]);
}

TEST(WalkerModel, Masses) {
  auto m = load("walker.xml");
  ASSERT_TRUE(m);
  const char* bodies[] = {"torso",      "right_thigh", "right_leg", "right_foot",
                          "left_thigh", "left_leg",    "left_foot"};
  const double masses[] = {10.67, 4.06, 2.78, 2.09, 4.06, 2.78, 2.09};
  double total = 0;
  for (int i = 0; i < 7; ++i) {
    const int id = mj_name2id(m.get(), mjOBJ_BODY, bodies[i]);
    ASSERT_EQ(id, i + 1) << bodies[i];
    EXPECT_NEAR(m->body_mass[id], masses[i], 0.01) << bodies[i];
    total += m->body_mass[id];
  }
  EXPECT_NEAR(total, 28.5, 0.1);
}

TEST(WalkerModel, ActuatorsAndJoints) {
  auto m = load("walker.xml");
  ASSERT_TRUE(m);
  const double gears[] = {100, 50, 20, 100, 50, 20};
  const char* actuated[] = {"right_hip", "right_knee", "right_ankle",
                            "left_hip",  "left_knee",  "left_ankle"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * i], gears[i]);
    EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_JOINT, m->actuator_trnid[2 * i]), actuated[i]);
    EXPECT_TRUE(m->actuator_ctrllimited[i]);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i], -1);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * i + 1], 1);
  }
  const int hip = mj_name2id(m.get(), mjOBJ_JOINT, "left_hip");
  EXPECT_NEAR(m->jnt_range[2 * hip], deg(-20), 1e-9);
  EXPECT_NEAR(m->jnt_range[2 * hip + 1], deg(100), 1e-9);
  const int knee = mj_name2id(m.get(), mjOBJ_JOINT, "right_knee");
  EXPECT_NEAR(m->jnt_range[2 * knee], deg(-150), 1e-9);
  EXPECT_DOUBLE_EQ(m->jnt_axis[3 * knee + 1], -1);  // walker class axis (0 -1 0)
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[knee]], 0.1);
  EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[knee]], 0.01);
  const int rooty = mj_name2id(m.get(), mjOBJ_JOINT, "rooty");
  EXPECT_FALSE(m->jnt_limited[rooty]);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[rooty]], 0);
  EXPECT_EQ(m->ncam, 2);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "side");
  EXPECT_EQ(m->nsensor, 1);
  EXPECT_EQ(m->sensor_type[0], mjSENS_SUBTREELINVEL);
}

TEST(WalkerModel, GeomsTouchOnlyTheFloor) {
  auto m = load("walker.xml");
  ASSERT_TRUE(m);
  const int floor = mj_name2id(m.get(), mjOBJ_GEOM, "floor");
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b) {
      const bool collide = (m->geom_contype[a] & m->geom_conaffinity[b]) ||
                           (m->geom_contype[b] & m->geom_conaffinity[a]);
      EXPECT_EQ(collide, a == floor || b == floor) << a << " " << b;
    }
}

TEST(CartpoleModel, Facts) {
  auto m = load("cartpole.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nv, 2);
  EXPECT_EQ(m->nu, 1);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  EXPECT_NEAR(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "cart")], 1.0, 1e-9);
  EXPECT_NEAR(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "pole_1")], 0.1, 1e-9);
  EXPECT_DOUBLE_EQ(m->actuator_gear[0], 10);
  const int slider = mj_name2id(m.get(), mjOBJ_JOINT, "slider");
  EXPECT_DOUBLE_EQ(m->jnt_range[2 * slider], -1.8);
  EXPECT_DOUBLE_EQ(m->jnt_range[2 * slider + 1], 1.8);
  EXPECT_DOUBLE_EQ(m->dof_damping[0], 5e-4);
  EXPECT_DOUBLE_EQ(m->dof_damping[1], 2e-6);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "fixed");
  // DMC's common visual settings and cartpole's energy flag.
  EXPECT_EQ(m->vis.quality.shadowsize, 2048);
  EXPECT_TRUE(m->opt.enableflags & mjENBL_ENERGY);
}

// The four DMC-100k models added for issue 15, against dm_control/suite/*.xml's facts.
int id(const ModelPtr& m, mjtObj type, const char* name) {
  const int i = mj_name2id(m.get(), type, name);
  EXPECT_GE(i, 0) << name;
  return i;
}

TEST(FingerModel, Facts) {
  auto m = load("finger.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 3);
  EXPECT_EQ(m->nu, 2);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.iterations, 200);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_GRAVITY);
  const int proximal = id(m, mjOBJ_JOINT, "proximal");
  EXPECT_NEAR(m->qpos0[m->jnt_qposadr[proximal]], deg(-90), 1e-12);  // ref -90
  EXPECT_NEAR(m->jnt_range[2 * proximal + 1], deg(110), 1e-9);
  EXPECT_DOUBLE_EQ(m->jnt_axis[3 * proximal + 1], -1);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[proximal]], 2.5);
  const int hinge = id(m, mjOBJ_JOINT, "hinge");
  EXPECT_FALSE(m->jnt_limited[hinge]);
  EXPECT_DOUBLE_EQ(m->dof_frictionloss[m->jnt_dofadr[hinge]], 0.1);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[hinge]], 0.5);  // spin sets .03 per episode
  EXPECT_DOUBLE_EQ(m->actuator_gear[0], 30);
  EXPECT_DOUBLE_EQ(m->actuator_gear[6], 15);
  EXPECT_EQ(m->nsensor, 12);
  EXPECT_EQ(m->sensor_type[id(m, mjOBJ_SENSOR, "touchtop")], mjSENS_TOUCH);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "cam0");
  // Only the distal link's capsule is contact-free (the fingertip is not).
  EXPECT_EQ(m->geom_contype[id(m, mjOBJ_GEOM, "distal")], 0);
  EXPECT_EQ(m->geom_contype[id(m, mjOBJ_GEOM, "fingertip")], 1);
}

TEST(ReacherModel, Facts) {
  auto m = load("reacher.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 2);
  EXPECT_EQ(m->nu, 2);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.02);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  EXPECT_FALSE(m->jnt_limited[id(m, mjOBJ_JOINT, "shoulder")]);
  const int wrist = id(m, mjOBJ_JOINT, "wrist");
  EXPECT_NEAR(m->jnt_range[2 * wrist], deg(-160), 1e-9);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[wrist]], 0.01);
  EXPECT_DOUBLE_EQ(m->actuator_gear[0], 0.05);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * id(m, mjOBJ_GEOM, "target")], 0.05);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * id(m, mjOBJ_GEOM, "finger")], 0.01);
  EXPECT_DOUBLE_EQ(m->body_pos[3 * id(m, mjOBJ_BODY, "finger")], 0.12);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "fixed");
}

TEST(CheetahModel, Facts) {
  auto m = load("cheetah.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nu, 6);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  double total = 0;
  for (int b = 1; b < m->nbody; ++b) total += m->body_mass[b];
  EXPECT_NEAR(total, 14.0, 1e-9);  // settotalmass
  const char* joints[] = {"rootx", "rootz",  "rooty", "bthigh", "bshin",
                          "bfoot", "fthigh", "fshin", "ffoot"};
  for (int j = 0; j < 9; ++j) EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_JOINT, j), joints[j]);
  const double gears[] = {120, 90, 60, 90, 60, 30};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(m->actuator_gear[6 * i], gears[i]);
  const int bthigh = id(m, mjOBJ_JOINT, "bthigh");
  EXPECT_DOUBLE_EQ(m->jnt_stiffness[bthigh], 240);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[bthigh]], 6);
  EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[bthigh]], 0.1);
  EXPECT_NEAR(m->jnt_range[2 * id(m, mjOBJ_JOINT, "fthigh") + 1], deg(0.4), 1e-12);
  EXPECT_NEAR(m->jnt_range[2 * id(m, mjOBJ_JOINT, "bfoot")], deg(-230), 1e-9);
  const int rooty = id(m, mjOBJ_JOINT, "rooty");
  EXPECT_FALSE(m->jnt_limited[rooty]);
  EXPECT_DOUBLE_EQ(m->jnt_stiffness[rooty], 0);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * id(m, mjOBJ_GEOM, "torso")], 0.4);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "side");
  EXPECT_EQ(m->sensor_type[0], mjSENS_SUBTREELINVEL);
}

TEST(BallInCupModel, Facts) {
  auto m = load("ball_in_cup.xml");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->nq, 4);
  EXPECT_EQ(m->nu, 2);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);  // MuJoCo's default
  const char* joints[] = {"cup_x", "cup_z", "ball_x", "ball_z"};
  for (int j = 0; j < 4; ++j) EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_JOINT, j), joints[j]);
  const int cup_x = id(m, mjOBJ_JOINT, "cup_x");
  EXPECT_DOUBLE_EQ(m->jnt_stiffness[cup_x], 20);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[cup_x]], 3);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[id(m, mjOBJ_JOINT, "ball_x")]], 0);
  EXPECT_DOUBLE_EQ(m->actuator_gear[0], 5);
  ASSERT_EQ(m->ntendon, 1);
  EXPECT_TRUE(m->tendon_limited[0]);
  EXPECT_DOUBLE_EQ(m->tendon_range[1], 0.3);  // the string's length
  const int target = id(m, mjOBJ_SITE, "target");
  EXPECT_DOUBLE_EQ(m->site_size[3 * target], 0.05);
  EXPECT_DOUBLE_EQ(m->site_size[3 * target + 2], 0.05);
  EXPECT_DOUBLE_EQ(m->site_pos[3 * target + 2], -0.05);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * id(m, mjOBJ_GEOM, "ball")], 0.025);
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_CAMERA, 0), "cam0");
}

}  // namespace
