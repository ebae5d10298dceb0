# Runnable programs. Command lines are parsed with CLI11 (Debian's libcli11-dev).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)

# hoil_example(NAME SOURCE): an example program named NAME.
function(hoil_example name source)
  hoil_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE CLI11::CLI11)
endfunction()

hoil_example(hoil-density-ratio-demo density_ratio_demo.cpp)
hoil_example(hoil-expert expert.cpp)
target_link_libraries(hoil-expert PRIVATE nlohmann_json::nlohmann_json)

if(HOIL_BUILD_TESTS)
  # The demo passes only if the trained discriminator comes within 2 points of the Bayes accuracy.
  add_test(NAME example_density_ratio_demo
           COMMAND hoil-density-ratio-demo --steps 800 --out ${CMAKE_CURRENT_BINARY_DIR}/density_ratio_demo)
endif()
