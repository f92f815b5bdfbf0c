# Helpers that keep each layer's CMakeLists.txt short.
#
#   vdock_add_library(NAME SOURCES a.cc b.cc DEPS other_target ...)
#   vdock_add_test(NAME SOURCES a_test.cc DEPS lib ...)      -> registered with CTest
#   vdock_add_benchmark(NAME SOURCES a_benchmark.cc DEPS lib ...)
#   vdock_check_layers(core geometry ...)                    -> the layer order, enforced

function(vdock_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  # The layer is the library's folder under src/ (vdock_check_layers).
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" layer "${rel}")
  set_target_properties(${name} PROPERTIES VDOCK_LAYER ${layer})
  set_property(GLOBAL APPEND PROPERTY VDOCK_LIBRARIES ${name})
endfunction()

# Fails the configure step when a layer library links a library of a later layer (or of
# none): `layers` is the dependency order, a layer may link only the layers before it and
# its own. Message: "vdock layer order: vdock_vehicle (vehicle) links vdock_estimate
# (estimate), a later layer".
function(vdock_check_layers)
  set(layers ${ARGN})
  get_property(libs GLOBAL PROPERTY VDOCK_LIBRARIES)
  foreach(lib ${libs})
    get_target_property(layer ${lib} VDOCK_LAYER)
    list(FIND layers ${layer} rank)
    if(rank LESS 0)
      message(FATAL_ERROR "vdock layer order: ${lib} is in src/${layer}, not a listed layer")
    endif()
    get_target_property(deps ${lib} LINK_LIBRARIES)
    foreach(dep ${deps})
      if(TARGET ${dep})
        get_target_property(dep_layer ${dep} VDOCK_LAYER)
        if(dep_layer)
          list(FIND layers ${dep_layer} dep_rank)
          if(dep_rank GREATER rank)
            message(FATAL_ERROR "vdock layer order: ${lib} (${layer}) links ${dep} "
                                "(${dep_layer}), a later layer")
          endif()
        endif()
      endif()
    endforeach()
  endforeach()
endfunction()

function(vdock_add_test name)
  if(NOT VDOCK_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

function(vdock_add_benchmark name)
  if(NOT VDOCK_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE VDOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
