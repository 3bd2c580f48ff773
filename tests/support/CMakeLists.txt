# fixtures shared by tests and benchmarks (campaign files, database files); benchmarks add this
# folder themselves when the tests are not built
add_library(graspctl_test_fixtures STATIC fixtures.cpp)
target_include_directories(graspctl_test_fixtures PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_test_fixtures PRIVATE graspctl_test_options)

# the replaced global operator new that counts allocations, for a test program of its own
add_library(graspctl_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(graspctl_allocation_counter PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(graspctl_allocation_counter PRIVATE graspctl_test_options)
