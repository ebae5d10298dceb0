foreach(test round_trip layout corrupt atomic dataset)
  hoil_add_test(test_data_${test} ${test}_test.cpp)
  # The version a written file records must be the project's.
  target_compile_definitions(test_data_${test} PRIVATE HOIL_PROJECT_VERSION="${PROJECT_VERSION}")
endforeach()
