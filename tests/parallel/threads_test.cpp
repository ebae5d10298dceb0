// Data-parallel training with ranks as threads of one process (thread_group.hpp): the checks of
// data_parallel_checks.hpp on groups of 1, 2 and 3 ranks, without MPI.
#include "check.hpp"
#include "parallel/data_parallel_checks.hpp"
#include "parallel/thread_group.hpp"

int main() {
  return hoil::test::run("test_parallel_threads", [] {
    hoil::test::ThreadGroup(1).run(hoil::test::check_alone_is_default);
    for (const int ranks : {2, 3}) {
      hoil::test::ThreadGroup(ranks).run(hoil::test::check_collectives);
      hoil::test::ThreadGroup(ranks).run(hoil::test::check_gradient_average);
      hoil::test::ThreadGroup(ranks).run(hoil::test::check_fair_grants);
      hoil::test::ThreadGroup(ranks).run(hoil::test::check_granted_queries_keep_preference);
    }
    hoil::test::ThreadGroup(2).run(hoil::test::check_ppo);
    hoil::test::ThreadGroup(2).run(hoil::test::check_gail);
    hoil::test::ThreadGroup(2).run(hoil::test::check_global_budget);
  });
}
