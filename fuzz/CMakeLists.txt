# libFuzzer targets (clang only): configure with -DHANDS_FUZZ=ON -DCMAKE_C_COMPILER=clang.
# The library is compiled again here with coverage instrumentation so that the fuzzer sees
# our code's branches (assimp itself, a system library, is not instrumented).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "HANDS_FUZZ needs clang: add -DCMAKE_C_COMPILER=clang")
endif()

set(HANDS_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
add_library(hands_fuzz_objects OBJECT ${HANDS_SOURCES})
target_compile_options(hands_fuzz_objects PRIVATE ${HANDS_FUZZ_FLAGS})
target_include_directories(hands_fuzz_objects PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(hands_fuzz_objects PUBLIC PkgConfig::CJSON PkgConfig::LAPACKE PkgConfig::ASSIMP
                      PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco ${HANDS_RENDER_LIBS} m)

add_executable(fuzz_import fuzz_import.c $<TARGET_OBJECTS:hands_fuzz_objects>)
target_compile_options(fuzz_import PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(fuzz_import PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_import PRIVATE hands_fuzz_objects)

add_executable(fuzz_json fuzz_json.c $<TARGET_OBJECTS:hands_fuzz_objects>)
target_compile_options(fuzz_json PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(fuzz_json PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_json PRIVATE hands_fuzz_objects)

add_executable(fuzz_glb fuzz_glb.c $<TARGET_OBJECTS:hands_fuzz_objects>)
target_compile_options(fuzz_glb PRIVATE -fsanitize=fuzzer,address,undefined -g)
target_link_options(fuzz_glb PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_glb PRIVATE hands_fuzz_objects)
