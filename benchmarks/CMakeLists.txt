# Google Benchmark targets. Measure release builds: -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native
find_package(benchmark REQUIRED)

# hoil_benchmark(NAME SOURCES...): a benchmark binary with Google Benchmark's main().
function(hoil_benchmark name)
  hoil_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark_main)
endfunction()

hoil_benchmark(hoil_bench_nn bench_nn.cpp)
hoil_benchmark(hoil_bench_losses bench_losses.cpp)
hoil_benchmark(hoil_bench_env bench_env.cpp)
# PPO end to end, in the same binary as the environment benchmarks (BM_RawMjStep is its floor).
hoil_benchmark(hoil_bench_e2e bench_e2e.cpp bench_env.cpp)
hoil_benchmark(hoil_bench_arcade bench_arcade.cpp)
if(TARGET hoil_ale)
  target_link_libraries(hoil_bench_arcade PRIVATE hoil_ale)
  target_compile_definitions(hoil_bench_arcade PRIVATE HOIL_BENCH_WITH_ALE=1)
endif()
