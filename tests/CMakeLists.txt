find_package(GTest REQUIRED)
include(GoogleTest)

# The paper's site compiled once per ctest run (tests/paper_artifact.hpp): ~8 s a process under
# the sanitizers, paid before by every test of these programs.
set(paper_artifact ${CMAKE_CURRENT_BINARY_DIR}/paper/mason_wall.artifact.json)
add_test(NAME PaperArtifact.Compile COMMAND sh -c "mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/paper' && \
  '$<TARGET_FILE:boomgov>' compile '${PROJECT_SOURCE_DIR}/sites/mason_wall.yaml' -o '${paper_artifact}' -q")
set_tests_properties(PaperArtifact.Compile PROPERTIES FIXTURES_SETUP paper_artifact COST 1000)  # first: others wait on it
set(paper_artifact_users artifact_validation constraint_set disturbance no_allocation paper_scenario planner reference_path verify)
# Programs with tests of 40 s and more under the sanitizers: started first (ctest -j runs the
# costliest first; a fresh clone has no measured costs), so that none of them ends the suite alone.
set(slow_programs campaign campaign_shards plan_cli planner verify)

# One test executable per file: tests/test_NAME.cpp -> boomgov_test_NAME.
function(boomgov_add_test name)
  add_executable(boomgov_test_${name} test_${name}.cpp ${ARGN})
  target_link_libraries(boomgov_test_${name} PRIVATE boomgov::compiler boomgov::runtime boomgov::report
    GTest::gtest_main boomgov_warnings)
  target_compile_definitions(boomgov_test_${name} PRIVATE
    BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOOMGOV_CLI="$<TARGET_FILE:boomgov>")
  add_dependencies(boomgov_test_${name} boomgov)
  set(properties "")
  if(name IN_LIST paper_artifact_users)
    target_compile_definitions(boomgov_test_${name} PRIVATE BOOMGOV_PAPER_ARTIFACT="${paper_artifact}")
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

boomgov_add_test(artifact)
boomgov_add_test(artifact_validation)
target_link_libraries(boomgov_test_artifact_validation PRIVATE boomgov::campaign)
boomgov_add_test(artifact_trust_cli)
boomgov_add_test(cli)
boomgov_add_test(constraint_set)
boomgov_add_test(crane_model)
boomgov_add_test(no_allocation)
boomgov_add_test(torque_limits)
target_link_libraries(boomgov_test_torque_limits PRIVATE boomgov::verify)
boomgov_add_test(paper_scenario)
boomgov_add_test(payload)
target_link_libraries(boomgov_test_payload PRIVATE boomgov::campaign)
boomgov_add_test(riccati)
boomgov_add_test(site_loader)
boomgov_add_test(maxdet_lmi)
boomgov_add_test(svg)
boomgov_add_test(swing_margin)
boomgov_add_test(tightening)
boomgov_add_test(loop_certificate)
boomgov_add_test(integral_action)
boomgov_add_test(inner_loop_cli)
boomgov_add_test(tangent_embedding)
boomgov_add_test(embedding_render)
boomgov_add_test(reference_path)
boomgov_add_test(planner)
target_link_libraries(boomgov_test_planner PRIVATE boomgov::planner)
boomgov_add_test(plan_cli)
boomgov_add_test(octree)
boomgov_add_test(trajectory_reader)
boomgov_add_test(verify)
boomgov_add_test(verify_cli)
# These build octrees directly to feed the readers, and use the verifier.
find_package(octomap REQUIRED)
target_include_directories(boomgov_test_octree SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(boomgov_test_octree PRIVATE ${OCTOMAP_LIBRARIES})
target_link_libraries(boomgov_test_verify PRIVATE boomgov::verify)

if(BOOMGOV_FUZZ)
  add_subdirectory(fuzz)
endif()

boomgov_add_test(disturbance)
boomgov_add_test(campaign)
target_link_libraries(boomgov_test_campaign PRIVATE boomgov::campaign)
boomgov_add_test(output_directory ../runtime/src/files.cpp)
# The writer's delay hook (BOOMGOV_TEST_WRITE_DELAY_MS) exists in this test's copy of files.cpp only.
target_compile_definitions(boomgov_test_output_directory PRIVATE BOOMGOV_TEST_HOOKS)
boomgov_add_test(cli_trust)
boomgov_add_test(campaign_shards)
target_link_libraries(boomgov_test_campaign_shards PRIVATE boomgov::campaign)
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
