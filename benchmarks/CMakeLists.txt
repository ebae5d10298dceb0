# Google Benchmark targets. Measure release builds: -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-march=native
find_package(benchmark REQUIRED)

# hoil_benchmark(NAME SOURCE): a benchmark binary with Google Benchmark's main().
function(hoil_benchmark name source)
  hoil_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE benchmark::benchmark_main)
endfunction()

hoil_benchmark(hoil_bench_nn bench_nn.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_losses.cpp)
  hoil_benchmark(hoil_bench_losses bench_losses.cpp)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_env.cpp)
  hoil_benchmark(hoil_bench_env bench_env.cpp)
endif()
