finemotion_add_library(io
  SOURCES
    atomic_file.cc
    csv_writer.cc
    format.cc
    input_error.cc
    svg_plot.cc
    svg_writer.cc
    task.cc
    task_loader.cc
    task_schema.cc
    units.cc
    detail/json.cc
    detail/yaml_reader.cc
  PUBLIC_DEPS finemotion::geometry Eigen3::Eigen
  # nlohmann-json is public only because io/detail/json.h (an internal header used by the
  # .cc files of higher modules) includes it; no public header does.
  PRIVATE_DEPS yaml-cpp)
target_link_libraries(finemotion_io PUBLIC nlohmann_json::nlohmann_json)
