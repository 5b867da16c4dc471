# One test binary per module (fewer links than one per file); each *_test.cc sits beside its code.
include(GoogleTest)
set(HGI_MODULES util geometry io eval report sim feature bow loop slam apps)
foreach(module ${HGI_MODULES})
  file(GLOB_RECURSE module_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/hgi/${module}/*_test.cc
       ${PROJECT_SOURCE_DIR}/src/${module}/*_test.cc)
  if(module_tests)
    set(target hgi_${module}_test)
    add_executable(${target} ${module_tests} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cc
                             ${CMAKE_CURRENT_SOURCE_DIR}/test_data.cc)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${target} PRIVATE hgi GTest::gtest)
    target_compile_definitions(${target} PRIVATE HGI_SLAM_EXE="$<TARGET_FILE:hgi_slam>"
                                                 HGI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${target} hgi_slam)
    hgi_set_warnings(${target})
    gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS ${module})
  endif()
endforeach()
