# Every cmd_*.cc registers one subcommand (see command.h).
file(GLOB VDOCK_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
# Link every layer library that exists; the linker keeps what the commands use.
set(VDOCK_APP_LIBS)
foreach(lib vdock_experiment vdock_control vdock_vehicle vdock_sim vdock_estimate vdock_learn vdock_vision
            vdock_io vdock_target vdock_calibration vdock_camera vdock_geometry vdock_core)
  if(TARGET ${lib})
    list(APPEND VDOCK_APP_LIBS ${lib})
  endif()
endforeach()

# The commands that include the learned detector (src/learn, libtorch) go into a second
# binary, vdock-learn, beside vdock: loading libtorch costs ~1 s at every start (its
# relocations and operator registry), which `vdock dock` and the other commands need not
# pay. vdock hands every command it does not have to vdock-learn (main.cc), so the
# command line is the same. Without the learn layer there is one binary.
set(VDOCK_CORE_COMMANDS)
set(VDOCK_LEARN_COMMANDS)
foreach(f ${VDOCK_COMMANDS})
  file(STRINGS ${f} uses_learn REGEX "#include \"learn/")
  if(uses_learn AND TARGET vdock_learn)
    list(APPEND VDOCK_LEARN_COMMANDS ${f})
  else()
    list(APPEND VDOCK_CORE_COMMANDS ${f})
  endif()
endforeach()

# The commands both binaries have, compiled once.
add_library(vdock_core_commands OBJECT ${VDOCK_CORE_COMMANDS})
# One unity batch for all of them: CLI11 2.1 is header-only and each translation unit that
# includes it compiles its implementation again (~18 s at -O3, ~80 s under ASan + UBSan).
set_target_properties(vdock_core_commands PROPERTIES UNITY_BUILD_BATCH_SIZE 0)
target_include_directories(vdock_core_commands PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vdock_core_commands PRIVATE ${VDOCK_APP_LIBS} CLI11::CLI11)

set(VDOCK_CORE_LIBS ${VDOCK_APP_LIBS})
list(REMOVE_ITEM VDOCK_CORE_LIBS vdock_learn)
add_executable(vdock main.cc $<TARGET_OBJECTS:vdock_core_commands>)
target_include_directories(vdock PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(vdock PRIVATE ${VDOCK_CORE_LIBS} CLI11::CLI11 Threads::Threads)
set_target_properties(vdock PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

if(VDOCK_LEARN_COMMANDS)
  add_executable(vdock-learn main.cc $<TARGET_OBJECTS:vdock_core_commands> ${VDOCK_LEARN_COMMANDS})
  target_include_directories(vdock-learn PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(vdock-learn PRIVATE ${VDOCK_APP_LIBS} CLI11::CLI11 Threads::Threads)
  set_target_properties(vdock-learn PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_definitions(vdock PRIVATE VDOCK_FORWARD_BINARY="vdock-learn")
  add_dependencies(vdock vdock-learn)  # building vdock gives the whole command line
endif()
