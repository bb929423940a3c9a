<?xml version="1.0"?>
<!-- A small biped written for passo's collision tests: primitives plus one mesh link. -->
<robot name="toy_biped">
  <link name="pelvis">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0"/><geometry><box size="0.10 0.16 0.06"/></geometry></collision>
  </link>
  <link name="torso">
    <inertial><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.10"/><geometry><box size="0.10 0.18 0.16"/></geometry></collision>
  </link>
  <joint name="waist" type="revolute">
    <parent link="pelvis"/><child link="torso"/><origin xyz="0 0 0.03"/><axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="5" velocity="5"/>
  </joint>
  <link name="head">
    <inertial><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><mesh filename="head.stl"/></geometry></collision>
  </link>
  <joint name="neck" type="continuous">
    <parent link="torso"/><child link="head"/><origin xyz="0 0 0.18"/><axis xyz="0 0 1"/>
  </joint>
  <!-- arms -->
  <link name="l_upper_arm">
    <inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.07"/><geometry><cylinder radius="0.02" length="0.14"/></geometry></collision>
  </link>
  <joint name="l_shoulder" type="revolute">
    <parent link="torso"/><child link="l_upper_arm"/><origin xyz="0 0.12 0.16"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="2.5" effort="5" velocity="5"/>
  </joint>
  <link name="l_forearm">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.018" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 0 -0.13"/><geometry><sphere radius="0.025"/></geometry></collision>
  </link>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/><child link="l_forearm"/><origin xyz="0 0 -0.14"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="5" velocity="5"/>
  </joint>
  <link name="r_upper_arm">
    <inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.07"/><geometry><cylinder radius="0.02" length="0.14"/></geometry></collision>
  </link>
  <joint name="r_shoulder" type="revolute">
    <parent link="torso"/><child link="r_upper_arm"/><origin xyz="0 -0.12 0.16"/><axis xyz="1 0 0"/>
    <limit lower="-2.5" upper="0.5" effort="5" velocity="5"/>
  </joint>
  <link name="r_forearm">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.06"/><geometry><cylinder radius="0.018" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 0 -0.13"/><geometry><sphere radius="0.025"/></geometry></collision>
  </link>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/><child link="r_forearm"/><origin xyz="0 0 -0.14"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.0" effort="5" velocity="5"/>
  </joint>
  <!-- legs -->
  <link name="l_thigh">
    <inertial><mass value="0.4"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.09"/><geometry><cylinder radius="0.03" length="0.16"/></geometry></collision>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="pelvis"/><child link="l_hip"/><origin xyz="0 0.05 -0.04"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="5"/>
  </joint>
  <link name="l_hip">
    <inertial><mass value="0.05"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip"/><child link="l_thigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="5" velocity="5"/>
  </joint>
  <link name="l_shin">
    <inertial><mass value="0.3"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.09" rpy="0 0.1 0"/><geometry><box size="0.05 0.05 0.16"/></geometry></collision>
  </link>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/><child link="l_shin"/><origin xyz="0 0 -0.18"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="5" velocity="5"/>
  </joint>
  <link name="l_foot">
    <inertial><mass value="0.1"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.02 0 -0.02"/><geometry><box size="0.14 0.07 0.02"/></geometry></collision>
  </link>
  <joint name="l_ankle" type="revolute">
    <parent link="l_shin"/><child link="l_foot"/><origin xyz="0 0 -0.18"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="5" velocity="5"/>
  </joint>
  <link name="r_thigh">
    <inertial><mass value="0.4"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.09"/><geometry><cylinder radius="0.03" length="0.16"/></geometry></collision>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="pelvis"/><child link="r_hip"/><origin xyz="0 -0.05 -0.04"/><axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="5" velocity="5"/>
  </joint>
  <link name="r_hip">
    <inertial><mass value="0.05"/><inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip"/><child link="r_thigh"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="5" velocity="5"/>
  </joint>
  <link name="r_shin">
    <inertial><mass value="0.3"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.09"/><geometry><box size="0.05 0.05 0.16"/></geometry></collision>
  </link>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/><child link="r_shin"/><origin xyz="0 0 -0.18"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.2" effort="5" velocity="5"/>
  </joint>
  <link name="r_foot">
    <inertial><mass value="0.1"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.02 0 -0.02"/><geometry><box size="0.14 0.07 0.02"/></geometry></collision>
  </link>
  <joint name="r_ankle" type="revolute">
    <parent link="r_shin"/><child link="r_foot"/><origin xyz="0 0 -0.18"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="5" velocity="5"/>
  </joint>
</robot>
