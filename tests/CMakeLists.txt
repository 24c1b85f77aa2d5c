# One cmocka program per source file: tests/<layer>/test_<file>.c tests src/<layer>/<file>.c.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_package(Python3 COMPONENTS Interpreter REQUIRED)

# The sanitizer build: LeakSanitizer ignores what Mesa's driver keeps for the process (lsan-mesa.supp).
set(HANDS_TEST_LSAN "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-mesa.supp:print_suppressions=0")

# GNU ld and lld take --wrap; elsewhere the allocation checks are skipped.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set(HANDS_TEST_COUNT_ALLOCATIONS ON)
endif()

file(GLOB HANDS_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.c)
foreach(src ${HANDS_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(layer ${dir} NAME)
  set(t ${layer}_${name})
  add_executable(${t} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/testutil.c)
  # the simulation tests share their block grasp (support/block_grasp.h)
  if(layer STREQUAL "sim")
    target_sources(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/block_grasp.c)
  endif()
  target_compile_options(${t} PRIVATE ${HANDS_C_WARNINGS})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/support)
  # tests/cli/test_<file>.c: cli/<file>.c is the program's, not the library's: compiled in here
  if(layer STREQUAL "cli")
    string(REGEX REPLACE "^test_" "" unit ${name})
    target_sources(${t} PRIVATE ${PROJECT_SOURCE_DIR}/cli/${unit}.c)
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/cli)
  endif()
  target_link_libraries(${t} PRIVATE hands_static PkgConfig::CMOCKA PkgConfig::CJSON PkgConfig::LAPACKE
                        PkgConfig::ASSIMP PkgConfig::CCD PkgConfig::QHULL mujoco::mujoco m)
  # Count the library's allocations (testutil.c), so "no allocation" claims are tested.
  if(HANDS_TEST_COUNT_ALLOCATIONS)
    target_compile_definitions(${t} PRIVATE HANDS_TEST_COUNT_ALLOCATIONS)
    target_link_options(${t} PRIVATE "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=aligned_alloc")
  endif()
  add_test(NAME ${t} COMMAND ${t})
  set_tests_properties(${t} PROPERTIES ENVIRONMENT
    "HANDS_SOURCE_DIR=${PROJECT_SOURCE_DIR};HANDS_EXE=$<TARGET_FILE:hands>;CMOCKA_MESSAGE_OUTPUT=stdout;${HANDS_TEST_LSAN}"
    TIMEOUT 600)
endforeach()

# End-to-end tests of the CLI: tests/e2e/test_*.py, each given the hands executable.
file(GLOB HANDS_E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_*.py)
foreach(src ${HANDS_E2E_TESTS})
  get_filename_component(name ${src} NAME_WE)
  # An installed sanitized library cannot be linked by a plain consumer; the Release run covers it.
  if(HANDS_SANITIZE AND name STREQUAL "test_install")
    continue()
  endif()
  add_test(NAME e2e_${name} COMMAND ${Python3_EXECUTABLE} ${src} $<TARGET_FILE:hands>)
  set_tests_properties(e2e_${name} PROPERTIES ENVIRONMENT
    "HANDS_SOURCE_DIR=${PROJECT_SOURCE_DIR};HANDS_BUILD_DIR=${PROJECT_BINARY_DIR};${HANDS_TEST_LSAN}" TIMEOUT 600)
endforeach()
