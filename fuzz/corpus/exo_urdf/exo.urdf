<?xml version="1.0" encoding="utf-8"?>
<!-- This URDF was automatically created by SolidWorks to URDF Exporter! -->
<robot name="exo">
  <link name="base_link">
    <inertial>
      <origin xyz="0.01 0.02 -0.1" rpy="0 0 1.5707963267948966" />
      <mass value="1.2" />
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003" />
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry><mesh filename="m.stl" /></geometry>
      <material name=""><color rgba="0.79 0.82 0.93 1" /></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry><mesh filename="m.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
  <link name="shank_link">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0" />
      <mass value="0.5" />
      <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.001" iyz="0" izz="0.0005" />
    </inertial>
    <visual>
      <geometry><mesh filename="m.stl" /></geometry>
    </visual>
  </link>
  <joint name="knee_joint" type="revolute">
    <origin xyz="0 0 -0.42" rpy="0 0 0" />
    <parent link="base_link" />
    <child link="shank_link" />
    <axis xyz="0 2 0" />
    <limit lower="-0.1" upper="2.0" effort="30" velocity="3" />
  </joint>
</robot>
