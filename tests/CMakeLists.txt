find_package(GTest REQUIRED)
include(GoogleTest)

# The paper's site compiled once per ctest run (tests/paper_artifact.hpp): ~8 s a process under
# the sanitizers, paid before by every test of these programs.
set(paper_artifact ${CMAKE_CURRENT_BINARY_DIR}/paper/mason_wall.artifact.json)
add_test(NAME PaperArtifact.Compile COMMAND sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/paper' && \
  '$<TARGET_FILE:boomgov>' compile '${PROJECT_SOURCE_DIR}/sites/mason_wall.yaml' -o '${paper_artifact}' -q")
set_tests_properties(PaperArtifact.Compile PROPERTIES FIXTURES_SETUP paper_artifact COST 1000)  # first: others wait on it
set(paper_artifact_users artifact_validation constraint_set navigation_field tracking_bound disturbance no_allocation paper_scenario planner predictive_margin reference_path verify)
# Programs with tests of 40 s and more under the sanitizers: started first (ctest -j runs the
# costliest first; a fresh clone has no measured costs), so that none of them ends the suite alone.
set(slow_programs campaign campaign_assist campaign_shards plan_cli planner predictive_margin verify)

# One test executable per file: tests/test_NAME.cpp -> boomgov_test_NAME, linked with GTest and
# the libraries it uses (LINK), so that a runtime test waits for no CGAL translation unit; CLI if
# it runs the boomgov command (BOOMGOV_CLI), which it is then built after; SOURCES: more sources.
# A paper-artifact user that does not link the compiler reads the fixture's file only
# (BOOMGOV_PAPER_ARTIFACT_ONLY, tests/paper_artifact.hpp).
set(runtime_level boomgov::runtime boomgov::simulation nlohmann_json::nlohmann_json)
set_property(GLOBAL PROPERTY boomgov_runtime_tests "")
function(boomgov_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "CLI" "" "LINK;SOURCES")
  add_executable(boomgov_test_${name} test_${name}.cpp ${arg_SOURCES})
  target_link_libraries(boomgov_test_${name} PRIVATE ${arg_LINK} GTest::gtest_main boomgov_warnings)
  target_compile_definitions(boomgov_test_${name} PRIVATE BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(arg_CLI)
    target_compile_definitions(boomgov_test_${name} PRIVATE BOOMGOV_CLI="$<TARGET_FILE:boomgov>")
    add_dependencies(boomgov_test_${name} boomgov)
  endif()
  # Tests of the runtime and the simulator alone: their link lines are checked below.
  set(outer ${arg_LINK})
  list(REMOVE_ITEM outer ${runtime_level})
  if(NOT outer AND ("boomgov::runtime" IN_LIST arg_LINK OR "boomgov::simulation" IN_LIST arg_LINK))
    set_property(GLOBAL APPEND PROPERTY boomgov_runtime_tests boomgov_test_${name})
  endif()
  set(properties "")
  if(name IN_LIST paper_artifact_users)
    target_compile_definitions(boomgov_test_${name} PRIVATE BOOMGOV_PAPER_ARTIFACT="${paper_artifact}")
    if(NOT "boomgov::compiler" IN_LIST arg_LINK)
      target_compile_definitions(boomgov_test_${name} PRIVATE BOOMGOV_PAPER_ARTIFACT_ONLY)
    endif()
    list(APPEND properties FIXTURES_REQUIRED paper_artifact)
  endif()
  if(name IN_LIST slow_programs)
    list(APPEND properties COST 100)
  endif()
  if(properties)
    gtest_discover_tests(boomgov_test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  else()
    gtest_discover_tests(boomgov_test_${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

boomgov_add_test(artifact LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(artifact_validation LINK boomgov::campaign boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(artifact_trust_cli CLI LINK nlohmann_json::nlohmann_json boomgov::runtime)
boomgov_add_test(cli CLI)
boomgov_add_test(constraint_set LINK boomgov::compiler boomgov::runtime)
boomgov_add_test(navigation_field LINK boomgov::simulation boomgov::runtime)
boomgov_add_test(crane_model LINK boomgov::design boomgov::simulation boomgov::runtime)
boomgov_add_test(no_allocation LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(torque_limits LINK boomgov::verify boomgov::report boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(paper_scenario LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(pitch_table LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(tracking_bound LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(predictive_margin LINK boomgov::compiler boomgov::simulation boomgov::runtime)
boomgov_add_test(payload CLI LINK boomgov::campaign boomgov::report boomgov::compiler boomgov::runtime)
boomgov_add_test(riccati LINK boomgov::design)
boomgov_add_test(site_loader LINK boomgov::compiler)
boomgov_add_test(maxdet_lmi LINK boomgov::design)
boomgov_add_test(svg LINK boomgov::report boomgov::runtime)
boomgov_add_test(swing_margin LINK boomgov::compiler boomgov::runtime)
boomgov_add_test(tightening LINK boomgov::compiler boomgov::runtime)
boomgov_add_test(loop_certificate LINK boomgov::compiler boomgov::design)
boomgov_add_test(loop_sweep LINK boomgov::design boomgov::runtime)
boomgov_add_test(integral_action LINK boomgov::compiler boomgov::design boomgov::simulation boomgov::runtime)
boomgov_add_test(inner_loop_cli CLI LINK boomgov::simulation)
boomgov_add_test(tangent_embedding LINK boomgov::compiler)
boomgov_add_test(embedding_render LINK boomgov::report boomgov::compiler)
boomgov_add_test(reference_path LINK boomgov::simulation boomgov::runtime)
boomgov_add_test(reference_clearance LINK boomgov::runtime)
boomgov_add_test(planner LINK boomgov::planner boomgov::compiler boomgov::runtime)
boomgov_add_test(plan_cli CLI LINK nlohmann_json::nlohmann_json)
boomgov_add_test(octree LINK boomgov::compiler)
boomgov_add_test(trajectory_reader LINK boomgov::report)
boomgov_add_test(run_report LINK boomgov::report)
boomgov_add_test(verify LINK boomgov::verify boomgov::report boomgov::compiler boomgov::runtime)
boomgov_add_test(verify_cli CLI)
# This one builds octrees directly to feed the reader.
find_package(octomap REQUIRED)
target_include_directories(boomgov_test_octree SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(boomgov_test_octree PRIVATE ${OCTOMAP_LIBRARIES})

if(BOOMGOV_FUZZ)
  add_subdirectory(fuzz)
endif()

boomgov_add_test(disturbance LINK boomgov::simulation boomgov::runtime)
boomgov_add_test(campaign LINK boomgov::campaign boomgov::compiler boomgov::runtime)
boomgov_add_test(campaign_assist LINK boomgov::campaign boomgov::planner boomgov::compiler boomgov::runtime)
boomgov_add_test(output_directory CLI LINK boomgov::compiler boomgov::runtime SOURCES ../runtime/src/files.cpp)
# The writer's delay hook (BOOMGOV_TEST_WRITE_DELAY_MS) exists in this test's copy of files.cpp only.
target_compile_definitions(boomgov_test_output_directory PRIVATE BOOMGOV_TEST_HOOKS)
boomgov_add_test(cli_trust CLI LINK boomgov::runtime)
boomgov_add_test(campaign_shards CLI LINK boomgov::campaign)
# The MPI run in the Release suite only: under ASan the ranks trip over OpenMPI's own memory use,
# and the ranks' code is the sanitized campaign the other tests run anyway.
if(TARGET boomgov_campaign_mpi AND NOT BOOMGOV_SANITIZE)
  find_program(BOOMGOV_MPIEXEC NAMES mpirun mpiexec)
  if(BOOMGOV_MPIEXEC)
    target_compile_definitions(boomgov_test_campaign_shards PRIVATE BOOMGOV_MPIRUN="${BOOMGOV_MPIEXEC}")
  endif()
endif()

# The C API, compiled as C99 (runtime/c): against the paper's artifact, compiled by the CLI first.
add_executable(boomgov_test_c_api test_c_api.c)
set_target_properties(boomgov_test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF LINKER_LANGUAGE CXX)
target_compile_options(boomgov_test_c_api PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${BOOMGOV_WERROR}>:-Werror>)
target_link_libraries(boomgov_test_c_api PRIVATE boomgov::c boomgov::runtime m)
set(c_api ${CMAKE_CURRENT_BINARY_DIR}/c_api)
add_test(NAME CApi.PaperArtifactSetup COMMAND sh -c "rm -rf '${c_api}' && mkdir -p '${c_api}' && \
  '$<TARGET_FILE:boomgov>' keygen -o '${c_api}/key' >/dev/null && '$<TARGET_FILE:boomgov>' keygen -o '${c_api}/other' >/dev/null && \
  '$<TARGET_FILE:boomgov>' compile '${PROJECT_SOURCE_DIR}/sites/mason_wall.yaml' -o '${c_api}/mason_wall.artifact.json' >/dev/null && \
  '$<TARGET_FILE:boomgov>' compile '${PROJECT_SOURCE_DIR}/sites/mason_wall.yaml' -o '${c_api}/signed.artifact.json' --sign '${c_api}/key.key' >/dev/null")
set_tests_properties(CApi.PaperArtifactSetup PROPERTIES FIXTURES_SETUP c_api_artifact)
add_test(NAME CApi.GovernsThroughTheCInterface COMMAND boomgov_test_c_api ${c_api}/mason_wall.artifact.json
  ${c_api}/signed.artifact.json ${c_api}/key.pub ${c_api}/other.pub)
set_tests_properties(CApi.GovernsThroughTheCInterface PROPERTIES FIXTURES_REQUIRED c_api_artifact)

# The Python module's tests (tests/python), with Debian's python3 and pytest.
if(TARGET boomgov_python)
  add_test(NAME Python.pytest COMMAND ${BOOMGOV_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT
    "PYTHONPATH=${BOOMGOV_PYTHON_DIR};BOOMGOV_CLI=$<TARGET_FILE:boomgov>;BOOMGOV_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# The layers: the runtime includes nothing from the simulator, the compiler or the tools.
add_test(NAME Layering.TheRuntimeIncludesNoOuterLayer COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/layering.sh ${PROJECT_SOURCE_DIR})

# Installation and packaging (issue 16), in the Release suite: the consumer links the installed
# (unsanitized) libraries with its own flags.
if(NOT BOOMGOV_SANITIZE AND NOT BOOMGOV_FUZZ)
  add_test(NAME Install.ConsumerBuildsAndRunsAgainstThePrefix COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh
    ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_consumer "${BOOMGOV_PYTHON}")
  add_test(NAME Package.DebianPackageListsItsFilesAndDependencies COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_contents.sh
    ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package)
  set_tests_properties(Install.ConsumerBuildsAndRunsAgainstThePrefix Package.DebianPackageListsItsFilesAndDependencies PROPERTIES TIMEOUT 300)
endif()

# The runtime's and the simulator's tests link none of the offline libraries (boomgov_add_test).
get_property(runtime_tests GLOBAL PROPERTY boomgov_runtime_tests)
add_test(NAME Layering.RuntimeTestsLinkNoOfflineLibrary COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/test_links.sh
  "${CMAKE_GENERATOR}" ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR} ${runtime_tests})
