# Tests of the `meshcolors` command: a GoogleTest binary that runs the built executable
# and checks its stdout, stderr, exit status and files. Labelled `cli`.
include(GoogleTest)
add_executable(cli_tests
    cli_harness.cpp
    cli_test.cpp
    atlas_cli_test.cpp
    pages_cli_test.cpp
    bake_cli_test.cpp
    gl_cli_test.cpp
    rt_cli_test.cpp
    robustness_cli_test.cpp
    edit_cli_test.cpp
    paint_cli_test.cpp
    export_cli_test.cpp
    transfer_cli_test.cpp
    nurbs_cli_test.cpp
    obj_freeform_cli_test.cpp
    memory_cli_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/support/test_data.cpp)
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# meshcolors::io only to compute expected values (cage positions) independently of the CLI.
target_link_libraries(cli_tests PRIVATE meshcolors::io GTest::gtest GTest::gtest_main)
target_compile_options(cli_tests PRIVATE ${MESHCOLORS_WARNINGS})
target_compile_definitions(cli_tests PRIVATE
    MESHCOLORS_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    MESHCOLORS_BINARY_DIR="${PROJECT_BINARY_DIR}"
    MESHCOLORS_CLI_PATH="$<TARGET_FILE:meshcolors>"
    MESHCOLORS_TEST_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_tests meshcolors)
# Painting (issue 11).

gtest_discover_tests(cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)
