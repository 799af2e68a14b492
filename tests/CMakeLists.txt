find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per file: tests/test_NAME.cpp -> boomgov_test_NAME.
function(boomgov_add_test name)
  add_executable(boomgov_test_${name} test_${name}.cpp ${ARGN})
  target_link_libraries(boomgov_test_${name} PRIVATE boomgov::compiler boomgov::runtime boomgov::report
    GTest::gtest_main boomgov_warnings)
  target_compile_definitions(boomgov_test_${name} PRIVATE
    BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOOMGOV_CLI="$<TARGET_FILE:boomgov>")
  add_dependencies(boomgov_test_${name} boomgov)
  gtest_discover_tests(boomgov_test_${name} DISCOVERY_TIMEOUT 60)
endfunction()

boomgov_add_test(artifact)
boomgov_add_test(cli)
boomgov_add_test(constraint_set)
boomgov_add_test(crane_model)
boomgov_add_test(no_allocation)
boomgov_add_test(paper_scenario)
boomgov_add_test(riccati)
boomgov_add_test(site_loader)
boomgov_add_test(maxdet_lmi)
boomgov_add_test(svg)
boomgov_add_test(swing_margin)
boomgov_add_test(tangent_embedding)
boomgov_add_test(embedding_render)

if(BOOMGOV_FUZZ)
  add_subdirectory(fuzz)
endif()

boomgov_add_test(disturbance)
boomgov_add_test(campaign)
target_link_libraries(boomgov_test_campaign PRIVATE boomgov::campaign)
boomgov_add_test(output_directory)
