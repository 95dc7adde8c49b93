include(GoogleTest)

# finemotion_add_test(<name> SOURCES ... DEPS ...): one GoogleTest binary in <build>/bin,
# its cases discovered by CTest. FINEMOTION_SOURCE_DIR lets tests find data/.
function(finemotion_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock
                        finemotion_compile_options)
  target_compile_definitions(${name} PRIVATE
    FINEMOTION_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
