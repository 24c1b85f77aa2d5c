# Each bench/*.c or bench/*.cpp is one program printing `name value unit` lines.
# C++ programs may use the peer libraries (Orocos KDL, FCL) for side-by-side figures.
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
# orocos-kdl.pc puts -std=c++11 in its Cflags: applied to the C helper it fails the build
# (-Werror), applied to C++ it overrides C++17. Drop -std flags from the peers' targets.
foreach(t PkgConfig::KDL PkgConfig::FCL)
  get_target_property(opts ${t} INTERFACE_COMPILE_OPTIONS)
  if(opts)
    list(FILTER opts EXCLUDE REGEX "^-std=")
    set_target_properties(${t} PROPERTIES INTERFACE_COMPILE_OPTIONS "${opts}")
  endif()
endforeach()

file(GLOB HANDS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(HANDS_BENCH_TARGETS "")
foreach(src ${HANDS_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/benchutil.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
  # the benchmarks' data (data/generic-hand/, ...) is read from the source tree
  target_compile_definitions(${name} PRIVATE HANDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # bench_eval runs the hands program itself (hands eval -j 2)
  target_compile_definitions(${name} PRIVATE HANDS_EXE="$<TARGET_FILE:hands>")
  add_dependencies(${name} hands)
  target_link_libraries(${name} PRIVATE hands_static PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::ASSIMP
                        PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco m)
  if(src MATCHES "\\.cpp$")
    target_link_libraries(${name} PRIVATE PkgConfig::KDL PkgConfig::FCL)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  else()
    target_compile_options(${name} PRIVATE ${HANDS_C_WARNINGS})
  endif()
  list(APPEND HANDS_BENCH_TARGETS ${name})
endforeach()
set(HANDS_BENCH_TARGETS ${HANDS_BENCH_TARGETS} PARENT_SCOPE)
