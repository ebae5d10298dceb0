hoil_add_test(test_core_spaces spaces_test.cpp)
hoil_add_test(test_core_random random_test.cpp)
hoil_add_test(test_core_archive archive_test.cpp)
hoil_add_test(test_core_concepts concepts_test.cpp)
