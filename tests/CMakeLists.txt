# Unit tests: every tests/test_*.c is one cmocka executable run by CTest. Files named
# test_models_*.c use ../shared/models (skipped when absent) and carry the label "models".
# End-to-end CLI tests: every tests/cli/*.sh, run with the srmesh binary as $1.
find_path(CMOCKA_INCLUDE_DIR cmocka.h REQUIRED)
find_library(CMOCKA_LIB cmocka REQUIRED)

get_filename_component(SRM_MODELS_DIR ${CMAKE_SOURCE_DIR}/../shared/models ABSOLUTE)
set(SRM_TEST_ENV "SRM_MODELS_DIR=${SRM_MODELS_DIR};SRM_TEST_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;SRM_BIN=$<TARGET_FILE:srmesh>")
if(SRM_SANITIZE)
  list(APPEND SRM_TEST_ENV "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1" "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

add_library(srm_testutil STATIC testutil.c)
target_include_directories(srm_testutil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src
  ${CMOCKA_INCLUDE_DIR} ${SUITESPARSE_INCLUDE_DIR} ${LBFGS_INCLUDE_DIR})
target_link_libraries(srm_testutil PUBLIC srmesh_static ${CMOCKA_LIB})

file(GLOB SRM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${SRM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE srm_testutil)
  add_test(NAME ${name} COMMAND ${name})
  if(name MATCHES "^test_models_")
    set_tests_properties(${name} PROPERTIES LABELS "models" TIMEOUT 1200)
  else()
    set_tests_properties(${name} PROPERTIES LABELS "unit" TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SRM_TEST_ENV}")
endforeach()

file(GLOB SRM_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${SRM_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:srmesh>)
  set_tests_properties(cli_${name} PROPERTIES LABELS "cli" TIMEOUT 900 ENVIRONMENT "${SRM_TEST_ENV}")
endforeach()
