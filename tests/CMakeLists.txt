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
  if(NOT name MATCHES "^test_diagnose_|^test_fit_balls$") # registered per case below
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES
      ENVIRONMENT "AUTOBAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 600)
  endif()
endforeach()

# Command-line tests: tests/cli/*.sh, run with the built program.
file(GLOB AUTOBAL_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${AUTOBAL_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:autobal> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_${name} PROPERTIES TIMEOUT 900)
endforeach()

# Statistical checks that fit the same rig many times, and fits of a
# correction or a delay beside the base parameters: too slow under the
# sanitizers, which the ASan run skips with -LE slow.
set_tests_properties(test_fit_covariance test_fit test_geometry_tolerance test_correction_fit test_mark_delay
  PROPERTIES LABELS slow)

# The diagnosis proof: one CTest per case (the executable runs the cases
# whose indices it is given), so the cases spread over the cores and each
# has its own time limit. name:count:cases run by .ci/run (label slow); the
# others carry the label proof and run with `scripts/test.sh --proof`
# (2-7 min each on 2 cores: all of them would take the suite past 30 min).
foreach(entry test_diagnose_friction:7:0,1,4,5 test_diagnose_geometry:12:0,6,7,8,10,11 test_diagnose_combined:14:
        test_diagnose_outside:12:0,3 test_diagnose_balls:1 test_diagnose_washer:3:0)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 count)
  list(LENGTH parts n_parts)
  set(in_ci "")
  if(n_parts GREATER 2)
    list(GET parts 2 in_ci)
    string(REPLACE "," ";" in_ci "${in_ci}")
  endif()
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    add_test(NAME ${name}_${i} COMMAND ${name} ${i})
    set(label proof)
    if(i IN_LIST in_ci)
      set(label slow)
    endif()
    set_tests_properties(${name}_${i} PROPERTIES LABELS ${label} TIMEOUT 1500
      ENVIRONMENT "AUTOBAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endforeach()
# Fits on every ball, one CTest a case (Release, 2 cores shared: two balls
# 50 s, three balls 90 s, hidden frames 30 s, not worse than the start 25 s): statistical fits like
# test_fit, so slow (the sanitizer run skips them; tests/cli/fit_balls.sh
# fits the bundled two-ball recording in every run).
# The three-ball case (1) is in the proof set, to hold the suite's time.
foreach(i RANGE 3)
  set(label slow)
  if(i EQUAL 1)
    set(label proof)
  endif()
  add_test(NAME test_fit_balls_${i} COMMAND test_fit_balls ${i})
  set_tests_properties(test_fit_balls_${i} PROPERTIES TIMEOUT 900 LABELS ${label}
    ENVIRONMENT "AUTOBAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
# The video -> fit chain: 16 s in Release, a fit under the sanitizers is minutes.
set_tests_properties(cli_video_fit PROPERTIES LABELS slow)
# A two-ball fit is a minute in Release and far longer under the sanitizers.
set_tests_properties(cli_fit_balls PROPERTIES LABELS slow)
