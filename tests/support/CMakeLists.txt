# fixtures shared by tests and benchmarks (campaign files, database files); benchmarks add this
# folder themselves when the tests are not built
add_library(graspctl_test_fixtures STATIC fixtures.cpp)
target_include_directories(graspctl_test_fixtures PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_test_fixtures PRIVATE graspctl_options)
