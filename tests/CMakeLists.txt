include(${PROJECT_SOURCE_DIR}/cmake/FinemotionTesting.cmake)

add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(contact)
add_subdirectory(control)
add_subdirectory(planner)
add_subdirectory(cli)
