<?xml version="1.0"?>
<!-- Generated from params/aircraft.yaml by generate_urdf (tiltwing_description.robot_model); test/description checks it against that file. -->
<robot name="tiltwing">
  <material name="body">
    <color rgba="0.85 0.85 0.88 1" />
  </material>
  <material name="wing">
    <color rgba="0.2 0.35 0.75 1" />
  </material>
  <material name="surface">
    <color rgba="0.95 0.55 0.1 1" />
  </material>
  <material name="rotor">
    <color rgba="0.1 0.1 0.1 0.6" />
  </material>
  <material name="gear">
    <color rgba="0.3 0.3 0.3 1" />
  </material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <mass value="750" />
      <inertia ixx="1400" ixy="0" ixz="0" iyy="1100" iyz="0" izz="2300" />
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="4.45 1 1.1" />
      </geometry>
      <material name="body" />
    </visual>
    <visual>
      <origin xyz="-2.1 3.1 0.7" rpy="0 0 0" />
      <geometry>
        <box size="0.65 0.04 0.923076923077" />
      </geometry>
      <material name="body" />
    </visual>
    <visual>
      <origin xyz="-2.1 -3.1 0.7" rpy="0 0 0" />
      <geometry>
        <box size="0.65 0.04 0.923076923077" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <link name="base_link_frd" />
  <joint name="base_link_to_frd" type="fixed">
    <parent link="base_link" />
    <child link="base_link_frd" />
    <origin xyz="0 0 0" rpy="3.14159265359 0 0" />
  </joint>
  <link name="skid_left">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="2.8 0.06 0.06" />
      </geometry>
      <material name="gear" />
    </visual>
  </link>
  <joint name="skid_left_mount" type="fixed">
    <parent link="base_link" />
    <child link="skid_left" />
    <origin xyz="0 0.9 -1" rpy="0 0 0" />
  </joint>
  <link name="skid_right">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0" />
      <geometry>
        <box size="2.8 0.06 0.06" />
      </geometry>
      <material name="gear" />
    </visual>
  </link>
  <joint name="skid_right_mount" type="fixed">
    <parent link="base_link" />
    <child link="skid_right" />
    <origin xyz="0 -0.9 -1" rpy="0 0 0" />
  </joint>
  <link name="airbrake_panel_left">
    <visual>
      <origin xyz="-0.25 0 0.02" rpy="0 0 0" />
      <geometry>
        <box size="0.5 0.8 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="airbrake_left" type="revolute">
    <parent link="base_link" />
    <child link="airbrake_panel_left" />
    <origin xyz="0.25 0.4 0.55" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="1.5707963" effort="0" velocity="0.5235988" />
  </joint>
  <link name="airbrake_panel_right">
    <visual>
      <origin xyz="-0.25 0 0.02" rpy="0 0 0" />
      <geometry>
        <box size="0.5 0.8 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="airbrake_right" type="revolute">
    <parent link="base_link" />
    <child link="airbrake_panel_right" />
    <origin xyz="0.25 -0.4 0.55" rpy="0 0 0" />
    <axis xyz="0 1 0" />
    <limit lower="0" upper="1.5707963" effort="0" velocity="0.5235988" />
  </joint>
  <link name="front_wing">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.4875 6.2 0.04" />
      </geometry>
      <material name="wing" />
    </visual>
  </link>
  <joint name="front_wing_tilt" type="revolute">
    <parent link="base_link" />
    <child link="front_wing" />
    <origin xyz="1.9 0 -0.2" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="0" upper="1.5707963" effort="0" velocity="0.523598775598" />
  </joint>
  <link name="prop_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_1_mount" type="fixed">
    <parent link="front_wing" />
    <child link="prop_1" />
    <origin xyz="0.5 2.325 0" rpy="0 0 0" />
  </joint>
  <link name="prop_2">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_2_mount" type="fixed">
    <parent link="front_wing" />
    <child link="prop_2" />
    <origin xyz="0.5 0.775 0" rpy="0 0 0" />
  </joint>
  <link name="prop_3">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_3_mount" type="fixed">
    <parent link="front_wing" />
    <child link="prop_3" />
    <origin xyz="0.5 -0.775 0" rpy="0 0 0" />
  </joint>
  <link name="prop_4">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_4_mount" type="fixed">
    <parent link="front_wing" />
    <child link="prop_4" />
    <origin xyz="0.5 -2.325 0" rpy="0 0 0" />
  </joint>
  <link name="elevon_1_surface">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.1625 3.1 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="elevon_1" type="revolute">
    <parent link="front_wing" />
    <child link="elevon_1_surface" />
    <origin xyz="-0.325 1.55 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.4363323" upper="0.4363323" effort="0" velocity="1.0471976" />
  </joint>
  <link name="elevon_2_surface">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.1625 3.1 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="elevon_2" type="revolute">
    <parent link="front_wing" />
    <child link="elevon_2_surface" />
    <origin xyz="-0.325 -1.55 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.4363323" upper="0.4363323" effort="0" velocity="1.0471976" />
  </joint>
  <link name="rear_wing">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.4875 6.2 0.04" />
      </geometry>
      <material name="wing" />
    </visual>
  </link>
  <joint name="rear_wing_tilt" type="revolute">
    <parent link="base_link" />
    <child link="rear_wing" />
    <origin xyz="-1.9 0 0.2" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="0" upper="1.5707963" effort="0" velocity="0.523598775598" />
  </joint>
  <link name="prop_5">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_5_mount" type="fixed">
    <parent link="rear_wing" />
    <child link="prop_5" />
    <origin xyz="0.5 2.325 0" rpy="0 0 0" />
  </joint>
  <link name="prop_6">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_6_mount" type="fixed">
    <parent link="rear_wing" />
    <child link="prop_6" />
    <origin xyz="0.5 0.775 0" rpy="0 0 0" />
  </joint>
  <link name="prop_7">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_7_mount" type="fixed">
    <parent link="rear_wing" />
    <child link="prop_7" />
    <origin xyz="0.5 -0.775 0" rpy="0 0 0" />
  </joint>
  <link name="prop_8">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.7" length="0.03" />
      </geometry>
      <material name="rotor" />
    </visual>
    <visual>
      <origin xyz="-0.25 0 0" rpy="0 1.57079632679 0" />
      <geometry>
        <cylinder radius="0.09" length="0.5" />
      </geometry>
      <material name="body" />
    </visual>
  </link>
  <joint name="prop_8_mount" type="fixed">
    <parent link="rear_wing" />
    <child link="prop_8" />
    <origin xyz="0.5 -2.325 0" rpy="0 0 0" />
  </joint>
  <link name="elevon_3_surface">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.1625 3.1 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="elevon_3" type="revolute">
    <parent link="rear_wing" />
    <child link="elevon_3_surface" />
    <origin xyz="-0.325 1.55 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.4363323" upper="0.4363323" effort="0" velocity="1.0471976" />
  </joint>
  <link name="elevon_4_surface">
    <visual>
      <origin xyz="-0.08125 0 0" rpy="0 0 0" />
      <geometry>
        <box size="0.1625 3.1 0.04" />
      </geometry>
      <material name="surface" />
    </visual>
  </link>
  <joint name="elevon_4" type="revolute">
    <parent link="rear_wing" />
    <child link="elevon_4_surface" />
    <origin xyz="-0.325 -1.55 0" rpy="0 0 0" />
    <axis xyz="0 -1 0" />
    <limit lower="-0.4363323" upper="0.4363323" effort="0" velocity="1.0471976" />
  </joint>
</robot>
