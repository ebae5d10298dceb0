// Code on pi_2's side holds handles of its samples' O_E views, but cannot read them: only the
// coexistence channel can make the key a store asks for.
#include "hoil/core/expert_view_store.hpp"
#include "hoil/core/spaces/box.hpp"
#ifdef HOIL_CONTROL
#include "hoil/process/coexistence_channel.hpp"
#endif

int main() {
  hoil::ExpertViewStore<hoil::Box<2>> store;
  const hoil::ExpertViewHandle handle = store.put({1.0f, 2.0f});
#ifdef HOIL_CONTROL
  hoil::process::CoexistenceChannel<hoil::Box<2>> channel(hoil::process::QueryBudget::absolute(1));
  (void)channel.query(channel.store().put({1.0f, 2.0f}));
  (void)handle;
#else
  (void)store.get(handle, hoil::ExpertViewKey{});
#endif
}
