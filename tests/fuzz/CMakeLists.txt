# The fuzz corpora replayed as tests (see cmake/DexwrenchFuzz.cmake, tools/fuzz.sh).
dexwrench_add_fuzz_replay(NAME mesh SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_mesh.cc)
dexwrench_add_fuzz_replay(NAME contacts SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_contacts.cc)
dexwrench_add_fuzz_replay(NAME pipeline SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_pipeline.cc)

get_property(replays GLOBAL PROPERTY DW_FUZZ_REPLAYS)
foreach(name ${replays})
  add_test(NAME fuzz_replay.${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
endforeach()
