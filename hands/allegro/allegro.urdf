<?xml version="1.0"?>
<!-- allegro_hand_right for dexwrench, transcribed from the BODex robot description (see allegro.json "provenance"). Collision and visual geometry: the collision spheres of allegro.json. Effort and velocity limits are placeholders; dexwrench reads position limits only. -->
<robot name="allegro_hand_right">
  <link name="base_link">
    <visual><origin xyz="-0.01 -0.015 -0.075"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 -0.034 -0.054"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 0 -0.049"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 -0.035 -0.016"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 0 -0.017"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 0.033 -0.019"/><geometry><sphere radius="0.025"/></geometry></visual>
    <visual><origin xyz="-0.01 0.01 -0.075"/><geometry><sphere radius="0.025"/></geometry></visual>
    <collision><origin xyz="-0.01 -0.015 -0.075"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 -0.034 -0.054"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 0 -0.049"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 -0.035 -0.016"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 0 -0.017"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 0.033 -0.019"/><geometry><sphere radius="0.025"/></geometry></collision>
    <collision><origin xyz="-0.01 0.01 -0.075"/><geometry><sphere radius="0.025"/></geometry></collision>
  </link>
  <link name="link_0.0"/>
  <link name="link_1.0">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_2.0">
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_3.0">
    <visual><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <visual><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <collision><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
    <collision><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <link name="link_3.0_tip">
    <visual><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <collision><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></collision>
  </link>
  <link name="link_4.0"/>
  <link name="link_5.0">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_6.0">
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_7.0">
    <visual><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <visual><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <collision><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
    <collision><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <link name="link_7.0_tip">
    <visual><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <collision><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></collision>
  </link>
  <link name="link_8.0"/>
  <link name="link_9.0">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.049"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.033"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_10.0">
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.032"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_11.0">
    <visual><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <visual><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></visual>
    <collision><origin xyz="-0.003 0 0.009"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.005 0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
    <collision><origin xyz="0.005 -0.01 0.012"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <link name="link_11.0_tip">
    <visual><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <collision><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></collision>
  </link>
  <link name="link_12.0">
    <visual><origin xyz="-0.02 0 0.02"/><geometry><sphere radius="0.03"/></geometry></visual>
    <collision><origin xyz="-0.02 0 0.02"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="link_13.0">
    <visual><origin xyz="0 0 0.01"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_14.0">
    <visual><origin xyz="0 0 0.01"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0 0 0.03"/><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><origin xyz="0 0 0.01"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0 0 0.03"/><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
  <link name="link_15.0">
    <visual><origin xyz="-0.002 0 0"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.002 0 0.014"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="-0.002 0 0.025"/><geometry><sphere radius="0.015"/></geometry></visual>
    <visual><origin xyz="0.005 0.01 0.027"/><geometry><sphere radius="0.005"/></geometry></visual>
    <visual><origin xyz="0.005 -0.01 0.027"/><geometry><sphere radius="0.005"/></geometry></visual>
    <collision><origin xyz="-0.002 0 0"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.002 0 0.014"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="-0.002 0 0.025"/><geometry><sphere radius="0.015"/></geometry></collision>
    <collision><origin xyz="0.005 0.01 0.027"/><geometry><sphere radius="0.005"/></geometry></collision>
    <collision><origin xyz="0.005 -0.01 0.027"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <link name="link_15.0_tip">
    <visual><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <collision><origin xyz="0 0 -0.001"/><geometry><sphere radius="0.0125"/></geometry></collision>
  </link>
  <joint name="joint_0.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_0.0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.087266 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_1.0" type="revolute">
    <parent link="link_0.0"/>
    <child link="link_1.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_2.0" type="revolute">
    <parent link="link_1.0"/>
    <child link="link_2.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_3.0" type="revolute">
    <parent link="link_2.0"/>
    <child link="link_3.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_3.0_tip" type="fixed">
    <parent link="link_3.0"/>
    <child link="link_3.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <joint name="joint_4.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_4.0"/>
    <origin xyz="0 0 0.0007" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_5.0" type="revolute">
    <parent link="link_4.0"/>
    <child link="link_5.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_6.0" type="revolute">
    <parent link="link_5.0"/>
    <child link="link_6.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_7.0" type="revolute">
    <parent link="link_6.0"/>
    <child link="link_7.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_7.0_tip" type="fixed">
    <parent link="link_7.0"/>
    <child link="link_7.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <joint name="joint_8.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_8.0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.087266 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_9.0" type="revolute">
    <parent link="link_8.0"/>
    <child link="link_9.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_10.0" type="revolute">
    <parent link="link_9.0"/>
    <child link="link_10.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_11.0" type="revolute">
    <parent link="link_10.0"/>
    <child link="link_11.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_11.0_tip" type="fixed">
    <parent link="link_11.0"/>
    <child link="link_11.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <joint name="joint_12.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_12.0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.6581 -1.5708"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.263" upper="1.396" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_13.0" type="revolute">
    <parent link="link_12.0"/>
    <child link="link_13.0"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_14.0" type="revolute">
    <parent link="link_13.0"/>
    <child link="link_14.0"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_15.0" type="revolute">
    <parent link="link_14.0"/>
    <child link="link_15.0"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_15.0_tip" type="fixed">
    <parent link="link_15.0"/>
    <child link="link_15.0_tip"/>
    <origin xyz="0 0 0.0423" rpy="0 0 0"/>
  </joint>
</robot>
