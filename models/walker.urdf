<?xml version="1.0"?>
<!-- The planar walker of models/walker.xml as a URDF, for rviz (RobotModel) and tools.
     Links named as the MuJoCo bodies have their frames exactly at the MuJoCo body frames.
     MuJoCo puts the knee and ankle hinges away from the child body's origin (joint pos);
     URDF cannot, so those joints drive a dummy "<joint>_pivot" link at the hinge, and a fixed
     joint carries the body frame on from there. The planar base (rootx, rootz slides and the
     rooty hinge) is a chain world -> base_x -> base_z -> torso. MuJoCo's unlimited slides get
     +-1000 m limits (URDF needs some). Capsules are drawn as cylinders capped by spheres.
     Masses and inertias: MuJoCo's (density 1000), in each link frame. test/sim/test_urdf.cpp checks all of this. -->
<robot name="walker">
  <material name="self"><color rgba="0.7 0.5 0.3 1"/></material>

  <link name="world"/>
  <joint name="rootx" type="prismatic">
    <parent link="world"/><child link="base_x"/>
    <origin xyz="0 0 1.3" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <link name="base_x"/>
  <joint name="rootz" type="prismatic">
    <parent link="base_x"/><child link="base_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <link name="base_z"/>
  <joint name="rooty" type="continuous">
    <parent link="base_z"/><child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="torso">
    <inertial><mass value="10.6730"/><inertia ixx="0.44316" ixy="0" ixz="0" iyy="0.44316" iyz="0" izz="0.02544"/></inertial>
    <visual><geometry><cylinder radius="0.07" length="0.6"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 0.3"/><geometry><sphere radius="0.07"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 -0.3"/><geometry><sphere radius="0.07"/></geometry><material name="self"/></visual>
    <collision><geometry><cylinder radius="0.07" length="0.74"/></geometry></collision>
  </link>

  <joint name="right_hip" type="revolute">
    <parent link="torso"/><child link="right_thigh"/>
    <origin xyz="0 -0.05 -0.3" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="1.745329" effort="100" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="right_thigh">
    <inertial><origin xyz="0 0 -0.225"/><mass value="4.0579"/><inertia ixx="0.09330" ixy="0" ixz="0" iyy="0.09330" iyz="0" izz="0.00494"/></inertial>
    <visual><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.05" length="0.45"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 -0.45"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <collision><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.05" length="0.55"/></geometry></collision>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/><child link="right_knee_pivot"/>
    <origin xyz="0 0 -0.45" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617994" upper="0" effort="50" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="right_knee_pivot"/>
  <joint name="right_leg_offset" type="fixed">
    <parent link="right_knee_pivot"/><child link="right_leg"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="right_leg">
    <inertial><mass value="2.7814"/><inertia ixx="0.07230" ixy="0" ixz="0" iyy="0.07230" iyz="0" izz="0.00218"/></inertial>
    <visual><geometry><cylinder radius="0.04" length="0.5"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 0.25"/><geometry><sphere radius="0.04"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 -0.25"/><geometry><sphere radius="0.04"/></geometry><material name="self"/></visual>
    <collision><geometry><cylinder radius="0.04" length="0.58"/></geometry></collision>
  </link>
  <joint name="right_ankle" type="revolute">
    <parent link="right_leg"/><child link="right_ankle_pivot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785398" upper="0.785398" effort="20" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="right_ankle_pivot"/>
  <joint name="right_foot_offset" type="fixed">
    <parent link="right_ankle_pivot"/><child link="right_foot"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
  </joint>
  <link name="right_foot">
    <inertial><mass value="2.0944"/><inertia ixx="0.00249" ixy="0" ixz="0" iyy="0.01394" iyz="0" izz="0.01394"/></inertial>
    <visual><origin rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <visual><origin xyz="-0.1 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <collision><origin rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>

  <joint name="left_hip" type="revolute">
    <parent link="torso"/><child link="left_thigh"/>
    <origin xyz="0 0.05 -0.3" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="1.745329" effort="100" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="left_thigh">
    <inertial><origin xyz="0 0 -0.225"/><mass value="4.0579"/><inertia ixx="0.09330" ixy="0" ixz="0" iyy="0.09330" iyz="0" izz="0.00494"/></inertial>
    <visual><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.05" length="0.45"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 -0.45"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <collision><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.05" length="0.55"/></geometry></collision>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/><child link="left_knee_pivot"/>
    <origin xyz="0 0 -0.45" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.617994" upper="0" effort="50" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="left_knee_pivot"/>
  <joint name="left_leg_offset" type="fixed">
    <parent link="left_knee_pivot"/><child link="left_leg"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
  </joint>
  <link name="left_leg">
    <inertial><mass value="2.7814"/><inertia ixx="0.07230" ixy="0" ixz="0" iyy="0.07230" iyz="0" izz="0.00218"/></inertial>
    <visual><geometry><cylinder radius="0.04" length="0.5"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 0.25"/><geometry><sphere radius="0.04"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0 0 -0.25"/><geometry><sphere radius="0.04"/></geometry><material name="self"/></visual>
    <collision><geometry><cylinder radius="0.04" length="0.58"/></geometry></collision>
  </link>
  <joint name="left_ankle" type="revolute">
    <parent link="left_leg"/><child link="left_ankle_pivot"/>
    <origin xyz="0 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785398" upper="0.785398" effort="20" velocity="100"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="left_ankle_pivot"/>
  <joint name="left_foot_offset" type="fixed">
    <parent link="left_ankle_pivot"/><child link="left_foot"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
  </joint>
  <link name="left_foot">
    <inertial><mass value="2.0944"/><inertia ixx="0.00249" ixy="0" ixz="0" iyy="0.01394" iyz="0" izz="0.01394"/></inertial>
    <visual><origin rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="self"/></visual>
    <visual><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <visual><origin xyz="-0.1 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="self"/></visual>
    <collision><origin rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
</robot>
