// Including the channel's header does not open a side door: CoexistenceAccess's key is private
// to the channel (and the evaluation-only diagnostics).
#include "hoil/process/coexistence_channel.hpp"
#include "hoil/core/spaces/box.hpp"

int main() {
  hoil::ExpertViewStore<hoil::Box<2>> store;
  const hoil::ExpertViewHandle handle = store.put({1.0f, 2.0f});
#ifdef HOIL_CONTROL
  (void)handle;
#else
  (void)store.get(handle, hoil::CoexistenceAccess::key());
#endif
}
