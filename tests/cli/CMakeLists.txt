# End-to-end: runs the finemotion binary as a user would.
finemotion_add_test(cli_test
  SOURCES contact_cli_test.cc plan_cli_test.cc robot_cli_test.cc schema_cli_test.cc
          simulate_cli_test.cc verify_cli_test.cc
          zones_cli_test.cc
  # finemotion::control for PlanJsonSchema, the text `finemotion schema plan` must print.
  DEPS finemotion::io finemotion::control tinyxml2::tinyxml2)
add_dependencies(cli_test finemotion)
target_compile_definitions(cli_test PRIVATE FINEMOTION_BIN="$<TARGET_FILE:finemotion>"
                          FINEMOTION_VERSION="${PROJECT_VERSION}")
