<?xml version="1.0"?>
<!-- Point-footed 3D biped of paper Sec. VII-B: five point masses, thigh and shank 0.5 m, hips
     0.2 m apart, 1 cm sphere feet. Masses: 16 kg hip and four 1 kg at the thigh and shank
     midpoints (20 kg in all, as the public model's 10 kg + 4 x 2.5 kg); the lighter legs are a
     documented deviation, see docs/robot_and_control.md (measured before/after).
     Actuation: per leg hip yaw (z), hip roll (x), hip pitch (y), knee (y) = 8 joints; see
     docs/robot_and_control.md for why 8 instead of the paper's 5.
     The base inertial origin is at zero: PyBullet reports the base pose of the inertial frame. -->
<robot name="biped">
  <link name="base">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="16.0"/>
      <inertia ixx="0.35" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0.6"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
    <visual><origin xyz="0 0 0"/><geometry><box size="0.1 0.3 0.1"/></geometry></visual>
  </link>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="base"/><child link="left_hip_yaw_link"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.7" effort="60.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="left_hip_yaw_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/><child link="left_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="150.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="left_hip_roll_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/><child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="left_thigh">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.4"/></geometry></collision>
    <visual><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></visual>
  </link>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/><child link="left_shank"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.5" effort="250.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="left_shank">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.02" length="0.35"/></geometry></collision>
    <visual><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></visual>
  </link>
  <joint name="left_foot_joint" type="fixed">
    <parent link="left_shank"/><child link="left_foot"/><origin xyz="0 0 -0.5" rpy="0 0 0"/>
  </joint>
  <link name="left_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.02"/></geometry></visual>
  </link>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="base"/><child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.1 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.7" effort="60.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="right_hip_yaw_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/><child link="right_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="150.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/><child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="250.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="right_thigh">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.4"/></geometry></collision>
    <visual><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></visual>
  </link>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/><child link="right_shank"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.5" effort="250.0" velocity="20.0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="right_shank">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="0 0 -0.225"/><geometry><cylinder radius="0.02" length="0.35"/></geometry></collision>
    <visual><origin xyz="0 0 -0.25"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></visual>
  </link>
  <joint name="right_foot_joint" type="fixed">
    <parent link="right_shank"/><child link="right_foot"/><origin xyz="0 0 -0.5" rpy="0 0 0"/>
  </joint>
  <link name="right_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.02"/></geometry></visual>
  </link>
</robot>
