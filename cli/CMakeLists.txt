# MPI reaches one file: mpi_ranks.cc is a library of its own so that MPI's include folders,
# flags and the FINEMOTION_WITH_MPI switch stay in it (a build without MPI compiles the same
# file as one rank).
finemotion_add_library(cli_mpi SOURCES mpi_ranks.cc PUBLIC_DEPS finemotion::io)
if(FINEMOTION_MPI)
  target_link_libraries(finemotion_cli_mpi PRIVATE MPI::MPI_CXX)
  target_compile_definitions(finemotion_cli_mpi PRIVATE FINEMOTION_WITH_MPI=1)
endif()

# The command logic lives in a library so that tests can drive it in-process; main.cc is
# the only file that includes CLI11 (it costs seconds to compile).
finemotion_add_library(cli
  SOURCES campaign_options.cc contact_command.cc export_mjcf_command.cc plan_command.cc pose_option.cc
          task_arm.cc task_option.cc
          quantity_option.cc robot_command.cc schema_command.cc simulate_command.cc
          verify_command.cc verify_zone_map.cc zones_command.cc
  PUBLIC_DEPS finemotion::verify finemotion::planner finemotion::sim finemotion::contact finemotion::control
              finemotion::io finemotion::cli_mpi)

add_executable(finemotion main.cc)
target_link_libraries(finemotion PRIVATE finemotion::cli CLI11::CLI11 finemotion_compile_options)
target_compile_definitions(finemotion PRIVATE FINEMOTION_VERSION="${PROJECT_VERSION}")
