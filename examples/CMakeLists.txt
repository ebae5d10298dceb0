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

if(HOIL_BUILD_TESTS)
  # The whole HOIL process, briefly, on Reacher: prepared once, reused by a second algorithm.
  set(mujoco_dir ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_reacher)
  set(mujoco_brief --task Reacher --steps 4096 --expert-steps 4096 --pi1-steps 2048 --episodes 3 --eval-every 4096
                   --eval-episodes 2 --work ${mujoco_dir})
  add_test(NAME example_mujoco_reacher_iwre COMMAND hoil-mujoco ${mujoco_brief} --algo iwre --out ${mujoco_dir}/iwre-1)
  set_tests_properties(example_mujoco_reacher_iwre PROPERTIES FIXTURES_SETUP mujoco_reacher
                       PASS_REGULAR_EXPRESSION "done: iwre on Reacher, final eval return")
  add_test(NAME example_mujoco_reacher_gail_reuses COMMAND hoil-mujoco ${mujoco_brief} --algo gail --out ${mujoco_dir}/gail-1)
  set_tests_properties(example_mujoco_reacher_gail_reuses PROPERTIES FIXTURES_REQUIRED mujoco_reacher
                       PASS_REGULAR_EXPRESSION "done: gail on Reacher" FAIL_REGULAR_EXPRESSION "\\[[1-4]/4\\]")
  set_tests_properties(example_mujoco_reacher_gail_reuses PROPERTIES FIXTURES_SETUP mujoco_reacher_runs)
  add_test(NAME example_compare COMMAND hoil-compare ${mujoco_dir} --csv ${mujoco_dir}/table.csv --plot ${mujoco_dir}/curves.svg)
  set_tests_properties(example_compare PROPERTIES FIXTURES_REQUIRED mujoco_reacher_runs
                       PASS_REGULAR_EXPRESSION "Reacher +gail +1 .*\nReacher +iwre +1")
  # Bad input is refused before anything trains.
  add_test(NAME example_mujoco_other_settings COMMAND hoil-mujoco ${mujoco_brief} --data-seed 2 --algo gail --out ${mujoco_dir}/x)
  set_tests_properties(example_mujoco_other_settings PROPERTIES FIXTURES_REQUIRED mujoco_reacher
                       PASS_REGULAR_EXPRESSION "was prepared with .*choose another --work folder")
  add_test(NAME example_mujoco_foreign_demos
           COMMAND ${CMAKE_COMMAND} -E copy ${mujoco_dir}/demos.h5 ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swimmer/demos.h5)
  set_tests_properties(example_mujoco_foreign_demos PROPERTIES FIXTURES_REQUIRED mujoco_reacher FIXTURES_SETUP foreign_demos)
  add_test(NAME example_mujoco_refuses_foreign_demos
           COMMAND hoil-mujoco --task Swimmer --algo iwre --steps 4096 --out ${CMAKE_CURRENT_BINARY_DIR}/example_mujoco_swimmer)
  set_tests_properties(example_mujoco_refuses_foreign_demos PROPERTIES FIXTURES_REQUIRED foreign_demos
                       PASS_REGULAR_EXPRESSION "hoil-mujoco: .*demos.h5" FAIL_REGULAR_EXPRESSION "\\[1/4\\]")
  add_test(NAME example_mujoco_unknown_algo COMMAND hoil-mujoco --task Hopper --algo dagger --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_unknown_algo PROPERTIES PASS_REGULAR_EXPRESSION "unknown algorithm 'dagger'; the algorithms are iwre, gail")
  add_test(NAME example_mujoco_bad_budget COMMAND hoil-mujoco --task Hopper --algo iwre --budget 1.5 --out ${CMAKE_CURRENT_BINARY_DIR}/unused)
  set_tests_properties(example_mujoco_bad_budget PROPERTIES PASS_REGULAR_EXPRESSION "query budget ratio 1.5 is outside \\(0, 1\\]")
endif()
