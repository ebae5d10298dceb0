# A type that misses a concept requirement must fail to compile at our entry point, with our
# message saying what is missing.
get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(flags "-std=c++20 -I${PROJECT_SOURCE_DIR}/include")
foreach(dir IN LISTS eigen_includes)
  string(APPEND flags " -I${dir}")
endforeach()

function(hoil_compile_fail_test name expected)
  add_test(NAME compile_fail_${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DFLAGS=${flags}"
                   -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp "-DEXPECT=${expected}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_compile_fail.cmake)
endfunction()

hoil_compile_fail_test(network_without_signature "hoil::Network: the type needs `static std::string signature()`")
hoil_compile_fail_test(optimizer_without_state "hoil::Optimizer: the type needs `save_state(hoil::ArchiveWriter&, prefix) const`")
hoil_compile_fail_test(space_without_flat_size "hoil::ObservationSpace: the type has no `flat_size() const`")
hoil_compile_fail_test(environment_without_views "hoil::HeterogeneousEnvironment: the type needs `expert_view(state) const`")
hoil_compile_fail_test(query_strategy_without_select "hoil::QueryStrategy: the type needs `void select(")
hoil_compile_fail_test(default_networks_discrete_actions "hoil::process::DefaultNetworks: continuous actions only")
hoil_compile_fail_test(sequential_size_mismatch "hoil::nn::Sequential: a layer's output_size differs from the next layer's input_size")
# pi_2's side cannot read O_E except through the coexistence channel (access errors are the
# compiler's own words; the expected text names our private key).
hoil_compile_fail_test(learner_reads_expert_view "ExpertViewKey::ExpertViewKey()' is private within this context")
hoil_compile_fail_test(learner_forges_access "hoil::CoexistenceAccess::key()' is private within this context")
hoil_compile_fail_test(pi2_environment_hides_expert_view "has no member named 'expert_view'")
