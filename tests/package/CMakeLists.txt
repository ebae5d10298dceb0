# The installed package is consumed by an outside project, configured and built inside the test.
add_test(NAME package_find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DCOMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_package.cmake)
set_tests_properties(package_find_package_consumer PROPERTIES PASS_REGULAR_EXPRESSION "consumer: hoil works")
