# The DH robot files of data/robots/ are compiled in, so built-in names work without the data
# folder; editing one re-runs CMake (CMAKE_CONFIGURE_DEPENDS).
set(FM_BUILTIN_ROBOTS "")
foreach(robot planar3r puma560 arm7)
  set(file ${PROJECT_SOURCE_DIR}/data/robots/${robot}.yaml)
  file(READ ${file} text)
  string(APPEND FM_BUILTIN_ROBOTS "    {\"${robot}\", R\"fmrobot(${text})fmrobot\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
configure_file(builtin_robots.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_robots.cc @ONLY)

finemotion_add_library(control
  SOURCES
    hybrid_controller.cc
    operational_space.cc
    plan.cc
    plan_executor.cc
    plan_file.cc
    plan_schema.cc
    robot_dynamics.cc
    robot_loader.cc
    robot_model.cc
    task_specification.cc
    urdf_loader.cc
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_robots.cc
  PUBLIC_DEPS finemotion::geometry finemotion::io Eigen3::Eigen
  # yaml-cpp for the DH files (through io/detail/yaml_reader.h), urdfdom for URDF, nlohmann-json
  # for plan files (control/plan_file.cc, through io/detail/json.h): all stay out of the public
  # headers.
  PRIVATE_DEPS yaml-cpp urdfdom::urdfdom_model PkgConfig::TINYXML nlohmann_json::nlohmann_json)
