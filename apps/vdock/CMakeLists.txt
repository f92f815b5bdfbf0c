# Every cmd_*.cc registers one subcommand (see command.h).
file(GLOB VDOCK_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(vdock main.cc ${VDOCK_COMMANDS})
target_include_directories(vdock PRIVATE ${PROJECT_SOURCE_DIR})
# Link every layer library that exists; the linker keeps what the commands use.
set(VDOCK_APP_LIBS)
foreach(lib vdock_experiment vdock_control vdock_vehicle vdock_sim vdock_estimate vdock_learn vdock_vision
            vdock_io vdock_target vdock_camera vdock_geometry vdock_core)
  if(TARGET ${lib})
    list(APPEND VDOCK_APP_LIBS ${lib})
  endif()
endforeach()
target_link_libraries(vdock PRIVATE ${VDOCK_APP_LIBS} CLI11::CLI11 Threads::Threads)
set_target_properties(vdock PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
