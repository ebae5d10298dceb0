hoil_add_test(test_env_mujoco_model model_test.cpp)
hoil_add_test(test_env_mujoco_views views_test.cpp)
hoil_add_test(test_env_mujoco_dynamics dynamics_test.cpp)
hoil_add_test(test_env_mujoco_errors errors_test.cpp)
hoil_add_test(test_env_mujoco_vector vector_test.cpp)
hoil_add_test(test_env_mujoco_replayed replayed_mujoco_test.cpp)

# The ALE adapter: built and run where ALE was found (cmake/hoilTargets.cmake), reported skipped
# otherwise. HOIL_ALE_ROM (and HOIL_ALE_ACTIONS) in the environment add the part that plays a ROM.
if(ale_FOUND)
  hoil_add_test(test_env_ale ale_test.cpp)
  target_link_libraries(test_env_ale PRIVATE hoil_ale)
else()
  add_test(NAME test_env_ale
           COMMAND ${CMAKE_COMMAND} -E echo "ALE not found (find_package(ale CONFIG)); the adapter test is skipped")
  set_tests_properties(test_env_ale PROPERTIES SKIP_REGULAR_EXPRESSION "ALE not found")
endif()
hoil_add_test(test_env_arcade_preprocessing arcade_preprocessing_test.cpp)
hoil_add_test(test_env_arcade_games arcade_games_test.cpp)
hoil_add_test(test_env_arcade_drawn_frames arcade_drawn_frames_test.cpp)
