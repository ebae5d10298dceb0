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
hoil_example(hoil-collect collect.cpp)
hoil_example(hoil-gail gail.cpp)
target_link_libraries(hoil-gail PRIVATE nlohmann_json::nlohmann_json)

if(HOIL_BUILD_TESTS)
  # The demo passes only if the trained discriminator comes within 2 points of the Bayes accuracy.
  add_test(NAME example_density_ratio_demo
           COMMAND hoil-density-ratio-demo --steps 800 --out ${CMAKE_CURRENT_BINARY_DIR}/density_ratio_demo)
endif()

if(HOIL_BUILD_TESTS)
  # An expert trained briefly, then rolled out into a dataset: the two programs work together.
  set(expert_dir ${CMAKE_CURRENT_BINARY_DIR}/example_expert_reacher)
  add_test(NAME example_expert_reacher
           COMMAND hoil-expert --task Reacher --steps 4096 --eval-every 4096 --eval-episodes 2 --out ${expert_dir})
  set_tests_properties(example_expert_reacher PROPERTIES FIXTURES_SETUP reacher_expert)
  add_test(NAME example_collect_reacher
           COMMAND hoil-collect --task Reacher --policy ${expert_dir}/policy --episodes 3 --out ${expert_dir}/demos.h5)
  set_tests_properties(example_collect_reacher PROPERTIES FIXTURES_REQUIRED reacher_expert
                       PASS_REGULAR_EXPRESSION "wrote .*demos.h5: 3 episodes of Reacher")
  set_tests_properties(example_collect_reacher PROPERTIES FIXTURES_SETUP reacher_demos)
  add_test(NAME example_gail_reacher
           COMMAND hoil-gail --task Reacher --demos ${expert_dir}/demos.h5 --episodes 3 --view expert --steps 4096 --eval-every 4096
                   --eval-episodes 2 --out ${expert_dir}/gail)
  set_tests_properties(example_gail_reacher PROPERTIES FIXTURES_REQUIRED reacher_demos
                       PASS_REGULAR_EXPRESSION "done: final eval return")
  add_test(NAME example_unknown_task COMMAND hoil-expert --task Cheetah --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_unknown_task PROPERTIES PASS_REGULAR_EXPRESSION "unknown MuJoCo task 'Cheetah'")
endif()

# hoil-mujoco: the HOIL process with any algorithm on any MuJoCo task (one unit per task).
hoil_executable(hoil-mujoco mujoco/main.cpp mujoco/task_hopper.cpp mujoco/task_walker2d.cpp mujoco/task_swimmer.cpp
                mujoco/task_reacher.cpp mujoco/task_humanoid.cpp)
target_link_libraries(hoil-mujoco PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
hoil_example(hoil-compare compare.cpp)
target_link_libraries(hoil-compare PRIVATE nlohmann_json::nlohmann_json)
