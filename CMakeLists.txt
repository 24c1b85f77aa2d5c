cmake_minimum_required(VERSION 3.20)
project(hands VERSION 0.1.0 LANGUAGES C CXX)

option(HANDS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDS_BUILD_TESTS "Build the test suite" ON)
option(HANDS_BUILD_BENCH "Build the benchmarks (needs Orocos KDL and FCL)" ON)
option(HANDS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(HANDS_C_WARNINGS -Wall -Wextra -Werror -pedantic)
if(HANDS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(QHULL REQUIRED IMPORTED_TARGET qhull_r)
# The renderer (src/render): headless EGL + OpenGL (glvnd's libOpenGL), libpng, cglm.
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
set(HANDS_RENDER_LIBS PkgConfig::EGL PkgConfig::OPENGL PkgConfig::PNG PkgConfig::CGLM)
set(HANDS_PC_REQUIRES "libcjson lapacke assimp ccd qhull_r egl opengl libpng cglm")
# MuJoCo (libmujoco-dev 2.2.2) ships a CMake package but no pkg-config file: hands.pc names it
# in Libs.private (HANDS_PC_LIBS_PRIVATE) instead of Requires.private.
find_package(mujoco REQUIRED)
set(HANDS_PC_LIBS_PRIVATE "-lmujoco -lm")

# Data files compiled into the library, so it works without its data folder installed.
function(hands_embed name source)
  set(HANDS_EMBED_NAME ${name})
  set(HANDS_EMBED_SOURCE ${source})
  file(READ ${PROJECT_SOURCE_DIR}/${source} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," HANDS_EMBED_BYTES "${hex}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/embed.c.in ${PROJECT_BINARY_DIR}/generated/${name}.c @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${source})
  set(HANDS_GENERATED_SOURCES ${HANDS_GENERATED_SOURCES} ${PROJECT_BINARY_DIR}/generated/${name}.c PARENT_SCOPE)
endfunction()
hands_embed(hands__goals_json data/goals.json)
# The WebXR generic hand (MIT, data/generic-hand) that the glTF exporter skins.
hands_embed(hands__rig_right_glb data/generic-hand/right.glb)
hands_embed(hands__rig_left_glb data/generic-hand/left.glb)

# ---- the library: one object set, built static and shared under the name "hands" ----
file(GLOB HANDS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*/*.c)
list(APPEND HANDS_SOURCES ${HANDS_GENERATED_SOURCES})
add_library(hands_objects OBJECT ${HANDS_SOURCES})
set_target_properties(hands_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET default)
target_compile_options(hands_objects PRIVATE $<$<COMPILE_LANGUAGE:C>:${HANDS_C_WARNINGS}>)
target_include_directories(hands_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hands_objects PUBLIC PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::ASSIMP
                      PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco ${HANDS_RENDER_LIBS} m)

add_library(hands_static STATIC $<TARGET_OBJECTS:hands_objects>)
add_library(hands_shared SHARED $<TARGET_OBJECTS:hands_objects>)
foreach(t hands_static hands_shared)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME hands)
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PRIVATE PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::ASSIMP
                        PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco ${HANDS_RENDER_LIBS} m)
endforeach()
set_target_properties(hands_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# ---- the command-line program ----
file(GLOB HANDS_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
add_executable(hands ${HANDS_CLI_SOURCES})
target_compile_options(hands PRIVATE ${HANDS_C_WARNINGS})
target_include_directories(hands PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/cli)
target_link_libraries(hands PRIVATE hands_static PkgConfig::CJSON PkgConfig::LAPACKE
                      PkgConfig::ASSIMP PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco ${HANDS_RENDER_LIBS} m)

if(HANDS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HANDS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HANDS_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install: library, headers, pkg-config file, CMake package ----
install(TARGETS hands_static hands_shared EXPORT handsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hands RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hands DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hands OPTIONAL)
configure_file(cmake/hands.pc.in ${PROJECT_BINARY_DIR}/hands.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/hands.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT handsTargets NAMESPACE hands:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hands)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/hands-config.cmake.in ${PROJECT_BINARY_DIR}/hands-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hands)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hands-config-version.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hands-config.cmake ${PROJECT_BINARY_DIR}/hands-config-version.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hands)
