# Loss expressions: values and gradients against closed forms and finite differences, saturation,
# composition, block boundaries, errors. That each public header compiles on its own is checked
# for the whole library by headers_compile_alone (tests/CMakeLists.txt).
hoil_add_test(test_loss_bce bce_test.cpp LABELS loss)
hoil_add_test(test_loss_importance_weights importance_weights_test.cpp LABELS loss)
hoil_add_test(test_loss_rejection rejection_test.cpp LABELS loss)
hoil_add_test(test_loss_ppo_terms ppo_terms_test.cpp LABELS loss)
hoil_add_test(test_loss_objectives objectives_test.cpp LABELS loss)
hoil_add_test(test_loss_errors errors_test.cpp LABELS loss)
hoil_add_test(test_loss_block_boundaries block_boundaries_test.cpp LABELS loss)
