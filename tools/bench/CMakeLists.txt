# Google Benchmark programs (docs/performance.md gives the figures and the commands).
find_package(benchmark REQUIRED)
foreach(name plant governor compiler)
  add_executable(boomgov_bench_${name} bench_${name}.cpp)
  target_link_libraries(boomgov_bench_${name} PRIVATE boomgov::compiler boomgov::runtime benchmark::benchmark boomgov_warnings)
  target_compile_definitions(boomgov_bench_${name} PRIVATE BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_executable(boomgov_bench_planner bench_planner.cpp)
target_link_libraries(boomgov_bench_planner PRIVATE boomgov::planner boomgov::compiler boomgov::runtime benchmark::benchmark boomgov_warnings)
target_compile_definitions(boomgov_bench_planner PRIVATE BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(boomgov_bench_verify bench_verify.cpp)
target_link_libraries(boomgov_bench_verify PRIVATE boomgov::compiler boomgov::runtime boomgov::report boomgov::verify_files
  benchmark::benchmark boomgov_warnings)
target_compile_definitions(boomgov_bench_verify PRIVATE BOOMGOV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
