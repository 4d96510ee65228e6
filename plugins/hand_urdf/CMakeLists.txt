# hand.urdf: hands from a URDF (parsed with urdfdom) and a sidecar JSON.
# urdfdom comes from Debian's liburdfdom-dev; without it the plugin is left out.
find_package(urdfdom QUIET)
if(NOT urdfdom_FOUND)
  message(STATUS "dexwrench: urdfdom not found, plugin hand_urdf left out (apt-get install liburdfdom-dev)")
  return()
endif()
dexwrench_add_plugin(NAME hand_urdf REGISTER register_hand_urdf
  SOURCES register.cc hand_urdf.cc
  LIBS urdfdom::urdfdom_model tinyxml)
# The fuzz target of the sidecar + URDF loader, replayed by the test suite (tools/fuzz.sh fuzzes it).
dexwrench_add_fuzz_replay(NAME hand_urdf SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_hand_urdf.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/hand_urdf.cc LIBS urdfdom::urdfdom_model tinyxml)
