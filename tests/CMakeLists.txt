# Unit tests (cmocka): one executable per tests/test_*.c, one CTest each.
file(GLOB AUTOBAL_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${AUTOBAL_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE autobal_core PkgConfig::CMOCKA)
  if(name MATCHES "^test_video")
    target_link_libraries(${name} PRIVATE autobal_video)
  endif()
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "AUTOBAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 600)
endforeach()

# Command-line tests: tests/cli/*.sh, run with the built program.
file(GLOB AUTOBAL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${AUTOBAL_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:autobal> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_${name} PROPERTIES TIMEOUT 900)
endforeach()

# Statistical checks that fit the same rig many times: too slow under the
# sanitizers, which the ASan run skips with -LE slow.
set_tests_properties(test_fit_covariance test_fit test_diagnose_friction
  test_diagnose_geometry test_diagnose_combined test_diagnose_outside PROPERTIES LABELS slow)
# The video -> fit chain: 16 s in Release, a fit under the sanitizers is minutes.
set_tests_properties(cli_video_fit PROPERTIES LABELS slow)
