<?xml version="1.0"?>
<!--
  bookbot: the book-fetching mobile manipulator of Tomizawa, Ohya and Yuta (paper 3.1).

  A two-wheeled base about 0.5 m on a side (its planar pose is three joints: base_x,
  base_y, base_yaw, so that one IK can move base and arm together), a 0.2 m riser, and a
  6-DOF arm of about 1.1 m:
    j1 shoulder yaw (z), j2 shoulder pitch (y), j3 elbow pitch (y), j4 wrist roll (x, along
    the forearm), j5 wrist pitch (y), j6 the swing joint (z of the hand).
  Joints 1 to 5 place and orient the hand; joint 6 swings the gripper. The two flat
  fingers slide symmetrically along the swing axis (finger_left, finger_right: each the
  distance of its inner face from the gripper's mid-plane, 0 to 35 mm, 70 mm opening).
  In the upright hand (j4 = 0) the gripper is stowed sideways (j6 = -90 deg) out of the
  camera's view; turning the wrist (j4) by 90 deg makes the swing axis horizontal along
  the shelf and the fingers point up, and j6 then swings them down into the gaps (fig. 13b).

  Frames: hand (on the swing axis), camera (x optical axis, y left, z up), laser
  (0.10 m below the camera, pitched 20 deg up), gripper (fingers along x, sliding along z,
  left finger at +z), finger_left_tip, finger_right_tip.
  All lengths in metres, angles in radians.
-->
<robot name="bookbot">
  <link name="world"/>

  <!-- The base's planar pose in the world frame. -->
  <link name="base_x_link"/>
  <link name="base_y_link"/>
  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100.0" upper="100.0" effort="100" velocity="0.3"/>
  </joint>
  <joint name="base_y" type="prismatic">
    <parent link="base_x_link"/>
    <child link="base_y_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-100.0" upper="100.0" effort="100" velocity="0.3"/>
  </joint>
  <joint name="base_yaw" type="revolute">
    <parent link="base_y_link"/>
    <child link="base_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="100" velocity="1.0"/>
  </joint>

  <!-- Base body: 0.5 m x 0.5 m, top at 0.5 m (YAMABICO, "50 cm in cubic size"). -->
  <link name="base_link">
    <collision name="base_body">
      <origin xyz="0 0 0.275"/>
      <geometry><box size="0.5 0.5 0.45"/></geometry>
    </collision>
  </link>

  <!-- The 0.2 m riser on top of the base. -->
  <link name="riser_link">
    <collision name="riser">
      <origin xyz="0 0 0.1"/>
      <geometry><box size="0.14 0.14 0.2"/></geometry>
    </collision>
  </link>
  <joint name="riser_mount" type="fixed">
    <parent link="base_link"/>
    <child link="riser_link"/>
    <origin xyz="0 0 0.5"/>
  </joint>

  <link name="link1">
    <collision name="shoulder">
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.12 0.12 0.1"/></geometry>
    </collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="riser_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="40" velocity="1.0"/>
  </joint>

  <link name="link2">
    <collision name="upper_arm">
      <origin xyz="0.21 0 0"/>
      <geometry><box size="0.34 0.08 0.08"/></geometry>
    </collision>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.92" upper="1.92" effort="40" velocity="0.8"/>
  </joint>

  <link name="link3">
    <collision name="forearm">
      <origin xyz="0.19 0 0"/>
      <geometry><box size="0.30 0.07 0.07"/></geometry>
    </collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.42 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.62" upper="2.62" effort="30" velocity="1.0"/>
  </joint>

  <link name="link4">
    <collision name="wrist">
      <origin xyz="0.03 0 0"/>
      <geometry><box size="0.04 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.38 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-4.7124" upper="4.7124" effort="15" velocity="2.0"/>
  </joint>

  <!-- The hand: camera on top, laser projector 0.10 m below it, swing axis at its front. -->
  <link name="hand_link">
    <collision name="hand_body">
      <origin xyz="0.0675 0 0.05"/>
      <geometry><box size="0.095 0.08 0.16"/></geometry>
    </collision>
  </link>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="hand_link"/>
    <origin xyz="0.06 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.36" upper="2.36" effort="10" velocity="1.5"/>
  </joint>

  <link name="hand"/>
  <joint name="hand_frame" type="fixed">
    <parent link="hand_link"/>
    <child link="hand"/>
    <origin xyz="0.14 0 0"/>
  </joint>
  <link name="camera"/>
  <joint name="camera_mount" type="fixed">
    <parent link="hand_link"/>
    <child link="camera"/>
    <origin xyz="0.09 0 0.10"/>
  </joint>
  <link name="laser"/>
  <joint name="laser_mount" type="fixed">
    <parent link="camera"/>
    <child link="laser"/>
    <origin xyz="0 0 -0.10" rpy="0 -0.3490658503988659 0"/>
  </joint>

  <!-- The gripper housing turns about the swing axis (hand z). -->
  <link name="gripper_link">
    <collision name="gripper_housing">
      <origin xyz="0 0 0"/>
      <geometry><box size="0.04 0.04 0.09"/></geometry>
    </collision>
  </link>
  <joint name="j6" type="revolute">
    <parent link="hand_link"/>
    <child link="gripper_link"/>
    <origin xyz="0.14 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="10" velocity="2.0"/>
  </joint>
  <link name="gripper"/>
  <joint name="gripper_frame" type="fixed">
    <parent link="gripper_link"/>
    <child link="gripper"/>
  </joint>

  <!-- Flat finger plates: 1.5 mm thick, 90 mm long, 30 mm wide, from x = 0.02 m. -->
  <link name="finger_left_link">
    <collision name="finger_left_plate">
      <origin xyz="0.045 0 0.00075"/>
      <geometry><box size="0.09 0.03 0.0015"/></geometry>
    </collision>
  </link>
  <joint name="finger_left" type="prismatic">
    <parent link="gripper_link"/>
    <child link="finger_left_link"/>
    <origin xyz="0.02 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.035" effort="20" velocity="0.05"/>
  </joint>
  <link name="finger_left_tip"/>
  <joint name="finger_left_tip_frame" type="fixed">
    <parent link="finger_left_link"/>
    <child link="finger_left_tip"/>
    <origin xyz="0.09 0 0"/>
  </joint>

  <link name="finger_right_link">
    <collision name="finger_right_plate">
      <origin xyz="0.045 0 -0.00075"/>
      <geometry><box size="0.09 0.03 0.0015"/></geometry>
    </collision>
  </link>
  <joint name="finger_right" type="prismatic">
    <parent link="gripper_link"/>
    <child link="finger_right_link"/>
    <origin xyz="0.02 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.035" effort="20" velocity="0.05"/>
  </joint>
  <link name="finger_right_tip"/>
  <joint name="finger_right_tip_frame" type="fixed">
    <parent link="finger_right_link"/>
    <child link="finger_right_tip"/>
    <origin xyz="0.09 0 0"/>
  </joint>
</robot>
