# Task files: units, the YAML loader and every validation rule.
finemotion_add_test(io_task_test
  SOURCES task_loader_test.cc units_test.cc
  DEPS finemotion::io)

# The task file's JSON Schema, checked with an independent validator (Python's jsonschema)
# against the shipped tasks and against tasks the loader rejects.
finemotion_add_test(io_task_schema_test
  SOURCES task_schema_test.cc
  DEPS finemotion::io)
target_compile_definitions(io_task_schema_test PRIVATE
  FINEMOTION_PYTHON3="${FINEMOTION_PYTHON3}")

# Output helpers: number formatting, JSON, CSV, SVG, atomic writes.
finemotion_add_test(io_output_test
  SOURCES
    atomic_file_test.cc
    csv_writer_test.cc
    format_test.cc
    json_test.cc
    svg_plot_test.cc
    svg_writer_test.cc
  DEPS finemotion::io tinyxml2::tinyxml2)
