# Simulation sources (owned by the sim work): one file per stage.
set(PYRO_CORE_SIM_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/parallel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/description.cpp
  ${CMAKE_CURRENT_LIST_DIR}/neighbors.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/emit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/velocity_stage.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stretch.cpp
  ${CMAKE_CURRENT_LIST_DIR}/diffuse.cpp
  ${CMAKE_CURRENT_LIST_DIR}/buoyancy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/combust.cpp
  ${CMAKE_CURRENT_LIST_DIR}/heat.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bodies.cpp
  ${CMAKE_CURRENT_LIST_DIR}/advect.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tracer_transfer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/kill.cpp
  ${CMAKE_CURRENT_LIST_DIR}/diagnostics.cpp)
