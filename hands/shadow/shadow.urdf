<?xml version="1.0"?>
<!-- shadow_hand_right for dexwrench, transcribed from the BODex robot description (see shadow.json "provenance"). Collision and visual geometry: the collision spheres of shadow.json. Effort and velocity limits are placeholders; dexwrench reads position limits only. -->
<robot name="shadow_hand_right">
  <link name="rh_forearm"/>
  <link name="rh_wrist"/>
  <link name="rh_palm">
    <visual><origin xyz="0.025 -0.005 0.015"/><geometry><sphere radius="0.02"/></geometry></visual>
    <visual><origin xyz="0.028 0 0.054"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="-0.02 -0.003 0.015"/><geometry><sphere radius="0.02"/></geometry></visual>
    <visual><origin xyz="0.029 0 0.074"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="-0.01 0 0.074"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="-0.01 0 0.053"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="0.009 0 0.053"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="0.01 0 0.077"/><geometry><sphere radius="0.0125"/></geometry></visual>
    <visual><origin xyz="0.001 0 0.029"/><geometry><sphere radius="0.02"/></geometry></visual>
    <collision><origin xyz="0.025 -0.005 0.015"/><geometry><sphere radius="0.02"/></geometry></collision>
    <collision><origin xyz="0.028 0 0.054"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="-0.02 -0.003 0.015"/><geometry><sphere radius="0.02"/></geometry></collision>
    <collision><origin xyz="0.029 0 0.074"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="-0.01 0 0.074"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="-0.01 0 0.053"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="0.009 0 0.053"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="0.01 0 0.077"/><geometry><sphere radius="0.0125"/></geometry></collision>
    <collision><origin xyz="0.001 0 0.029"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <link name="rh_thbase"/>
  <link name="rh_thproximal">
    <visual><origin xyz="0 -0.002 0.005"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 0 0.037"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="0 -0.001 0.021"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="0 -0.002 0.005"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 0 0.037"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="0 -0.001 0.021"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="rh_thhub"/>
  <link name="rh_thmiddle">
    <visual><origin xyz="0.001 0 0.012"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0.001 0 0.028"/><geometry><sphere radius="0.01"/></geometry></visual>
    <collision><origin xyz="0.001 0 0.012"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0.001 0 0.028"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="rh_thdistal">
    <visual><origin xyz="0 0.001 0.015"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0 0.002 0.027"/><geometry><sphere radius="0.008"/></geometry></visual>
    <collision><origin xyz="0 0.001 0.015"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0 0.002 0.027"/><geometry><sphere radius="0.008"/></geometry></collision>
  </link>
  <link name="rh_ffknuckle"/>
  <link name="rh_ffproximal">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></collision>
  </link>
  <link name="rh_ffmiddle">
    <visual><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></visual>
    <collision><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="rh_ffdistal">
    <visual><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></collision>
  </link>
  <link name="rh_mfknuckle"/>
  <link name="rh_mfproximal">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></collision>
  </link>
  <link name="rh_mfmiddle">
    <visual><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></visual>
    <collision><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="rh_mfdistal">
    <visual><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></collision>
  </link>
  <link name="rh_rfknuckle"/>
  <link name="rh_rfproximal">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></collision>
  </link>
  <link name="rh_rfmiddle">
    <visual><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></visual>
    <collision><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="rh_rfdistal">
    <visual><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></collision>
  </link>
  <link name="rh_lfmetacarpal">
    <visual><origin xyz="-0.025 0 0.038"/><geometry><sphere radius="0.012"/></geometry></visual>
    <visual><origin xyz="-0.012 0 0.019"/><geometry><sphere radius="0.012"/></geometry></visual>
    <collision><origin xyz="-0.025 0 0.038"/><geometry><sphere radius="0.012"/></geometry></collision>
    <collision><origin xyz="-0.012 0 0.019"/><geometry><sphere radius="0.012"/></geometry></collision>
  </link>
  <link name="rh_lfknuckle"/>
  <link name="rh_lfproximal">
    <visual><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></visual>
    <visual><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="0 0 0.034"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.017"/><geometry><sphere radius="0.0095"/></geometry></collision>
  </link>
  <link name="rh_lfmiddle">
    <visual><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></visual>
    <visual><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></visual>
    <collision><origin xyz="0 0 0.002"/><geometry><sphere radius="0.009"/></geometry></collision>
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <link name="rh_lfdistal">
    <visual><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></visual>
    <visual><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></visual>
    <collision><origin xyz="0 0 0.001"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.012"/><geometry><sphere radius="0.008"/></geometry></collision>
    <collision><origin xyz="0 0.001 0.022"/><geometry><sphere radius="0.0075"/></geometry></collision>
  </link>
  <joint name="rh_WRJ2" type="revolute">
    <parent link="rh_forearm"/>
    <child link="rh_wrist"/>
    <origin xyz="0.01 0 0.21301" rpy="0 0 1.5708"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="0.17453" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_WRJ1" type="revolute">
    <parent link="rh_wrist"/>
    <child link="rh_palm"/>
    <origin xyz="0 0 0.034" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.69813" upper="0.48869" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_THJ5" type="revolute">
    <parent link="rh_palm"/>
    <child link="rh_thbase"/>
    <origin xyz="0.034 -0.00858 0.029" rpy="0 0.7854 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.0472" upper="1.0472" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_THJ4" type="revolute">
    <parent link="rh_thbase"/>
    <child link="rh_thproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.2217" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_THJ3" type="revolute">
    <parent link="rh_thproximal"/>
    <child link="rh_thhub"/>
    <origin xyz="0 0 0.038" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.20944" upper="0.20944" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_THJ2" type="revolute">
    <parent link="rh_thhub"/>
    <child link="rh_thmiddle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.69813" upper="0.69813" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_THJ1" type="revolute">
    <parent link="rh_thmiddle"/>
    <child link="rh_thdistal"/>
    <origin xyz="0 0 0.032" rpy="0 0 -1.5708"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_FFJ4" type="revolute">
    <parent link="rh_palm"/>
    <child link="rh_ffknuckle"/>
    <origin xyz="0.033 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34907" upper="0.34907" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_FFJ3" type="revolute">
    <parent link="rh_ffknuckle"/>
    <child link="rh_ffproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_FFJ2" type="revolute">
    <parent link="rh_ffproximal"/>
    <child link="rh_ffmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_FFJ1" type="revolute">
    <parent link="rh_ffmiddle"/>
    <child link="rh_ffdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_MFJ4" type="revolute">
    <parent link="rh_palm"/>
    <child link="rh_mfknuckle"/>
    <origin xyz="0.011 0 0.099" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.34907" upper="0.34907" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_MFJ3" type="revolute">
    <parent link="rh_mfknuckle"/>
    <child link="rh_mfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_MFJ2" type="revolute">
    <parent link="rh_mfproximal"/>
    <child link="rh_mfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_MFJ1" type="revolute">
    <parent link="rh_mfmiddle"/>
    <child link="rh_mfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_RFJ4" type="revolute">
    <parent link="rh_palm"/>
    <child link="rh_rfknuckle"/>
    <origin xyz="-0.011 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34907" upper="0.34907" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_RFJ3" type="revolute">
    <parent link="rh_rfknuckle"/>
    <child link="rh_rfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_RFJ2" type="revolute">
    <parent link="rh_rfproximal"/>
    <child link="rh_rfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_RFJ1" type="revolute">
    <parent link="rh_rfmiddle"/>
    <child link="rh_rfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_LFJ5" type="revolute">
    <parent link="rh_palm"/>
    <child link="rh_lfmetacarpal"/>
    <origin xyz="-0.033 0 0.02071" rpy="0 0.61086 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.7854" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_LFJ4" type="revolute">
    <parent link="rh_lfmetacarpal"/>
    <child link="rh_lfknuckle"/>
    <origin xyz="-0.037736 0 0.053892" rpy="0 -0.61086 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.34907" upper="0.34907" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_LFJ3" type="revolute">
    <parent link="rh_lfknuckle"/>
    <child link="rh_lfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2618" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_LFJ2" type="revolute">
    <parent link="rh_lfproximal"/>
    <child link="rh_lfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
  <joint name="rh_LFJ1" type="revolute">
    <parent link="rh_lfmiddle"/>
    <child link="rh_lfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5708" effort="1" velocity="1"/>
  </joint>
</robot>
