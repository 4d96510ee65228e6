<?xml version="1.0"?>
<!-- leap_hand_right for dexwrench, transcribed from the BODex robot description (see leap.json "provenance"). Collision and visual geometry: the collision spheres of leap.json. Effort and velocity limits are placeholders; dexwrench reads position limits only. -->
<robot name="leap_hand_right">
  <link name="hand_base_link">
    <visual><origin xyz="-0.04 0.004 -0.012"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.04 -0.036 -0.012"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.04 -0.076 -0.012"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.075 -0.055 -0.012"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.009 0.009 -0.012"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.009 -0.037 -0.012"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.009 -0.082 -0.012"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="-0.04 0.004 -0.012"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.04 -0.036 -0.012"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.04 -0.076 -0.012"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.075 -0.055 -0.012"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.009 0.009 -0.012"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.009 -0.037 -0.012"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.009 -0.082 -0.012"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="mcp_joint">
    <visual><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="pip">
    <visual><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="dip">
    <visual><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="fingertip">
    <visual><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="mcp_joint_2">
    <visual><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="pip_2">
    <visual><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="dip_2">
    <visual><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="fingertip_2">
    <visual><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="mcp_joint_3">
    <visual><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="-0.027 0.052 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.027 0.032 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="pip_3">
    <visual><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.014 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.001 0 -0.011"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="dip_3">
    <visual><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0.002 -0.022 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.02"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.002 -0.046 0.01"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.014 -0.035 0.015"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="fingertip_3">
    <visual><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 -0.024 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 -0.038 0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="pip_4">
    <visual><origin xyz="-0.005 0 -0.012"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="-0.005 0 -0.012"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="thumb_pip"/>
  <link name="thumb_dip">
    <visual><origin xyz="0 0.002 -0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0.022 -0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0.002 -0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0.022 -0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="thumb_fingertip">
    <visual><origin xyz="0 -0.002 -0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 -0.01 -0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 -0.03 -0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 -0.05 -0.014"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 -0.002 -0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 -0.01 -0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 -0.03 -0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 -0.05 -0.014"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="hand_base_link"/>
    <child link="mcp_joint"/>
    <origin xyz="-0.0070952 0.023058 -0.018722" rpy="1.5708 1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.314" upper="2.23" effort="1" velocity="1"/>
  </joint>
  <joint name="j0" type="revolute">
    <parent link="mcp_joint"/>
    <child link="pip"/>
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.5708 0 1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047" upper="1.047" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="pip"/>
    <child link="dip"/>
    <origin xyz="0.015 0.0143 -0.013" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.506" upper="1.885" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="dip"/>
    <child link="fingertip"/>
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.366" upper="2.042" effort="1" velocity="1"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="hand_base_link"/>
    <child link="mcp_joint_2"/>
    <origin xyz="-0.0070952 -0.022392 -0.018722" rpy="1.5708 1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.314" upper="2.23" effort="1" velocity="1"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="mcp_joint_2"/>
    <child link="pip_2"/>
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.5708 0 1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047" upper="1.047" effort="1" velocity="1"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="pip_2"/>
    <child link="dip_2"/>
    <origin xyz="0.015 0.0143 -0.013" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.506" upper="1.885" effort="1" velocity="1"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="dip_2"/>
    <child link="fingertip_2"/>
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.366" upper="2.042" effort="1" velocity="1"/>
  </joint>
  <joint name="j9" type="revolute">
    <parent link="hand_base_link"/>
    <child link="mcp_joint_3"/>
    <origin xyz="-0.0070952 -0.067842 -0.018722" rpy="1.5708 1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.314" upper="2.23" effort="1" velocity="1"/>
  </joint>
  <joint name="j8" type="revolute">
    <parent link="mcp_joint_3"/>
    <child link="pip_3"/>
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.5708 0 1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047" upper="1.047" effort="1" velocity="1"/>
  </joint>
  <joint name="j10" type="revolute">
    <parent link="pip_3"/>
    <child link="dip_3"/>
    <origin xyz="0.015 0.0143 -0.013" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.506" upper="1.885" effort="1" velocity="1"/>
  </joint>
  <joint name="j11" type="revolute">
    <parent link="dip_3"/>
    <child link="fingertip_3"/>
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.366" upper="2.042" effort="1" velocity="1"/>
  </joint>
  <joint name="j12" type="revolute">
    <parent link="hand_base_link"/>
    <child link="pip_4"/>
    <origin xyz="-0.069395 -0.0012422 -0.021622" rpy="0 1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.349" upper="2.094" effort="1" velocity="1"/>
  </joint>
  <joint name="j13" type="revolute">
    <parent link="pip_4"/>
    <child link="thumb_pip"/>
    <origin xyz="0 0.0143 -0.013" rpy="1.5708 -1.5708 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.47" upper="2.443" effort="1" velocity="1"/>
  </joint>
  <joint name="j14" type="revolute">
    <parent link="thumb_pip"/>
    <child link="thumb_dip"/>
    <origin xyz="0 0.0145 -0.017" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.2" upper="1.9" effort="1" velocity="1"/>
  </joint>
  <joint name="j15" type="revolute">
    <parent link="thumb_dip"/>
    <child link="thumb_fingertip"/>
    <origin xyz="0 0.0466 0.0002" rpy="0 0 3.1416"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.34" upper="1.88" effort="1" velocity="1"/>
  </joint>
</robot>
