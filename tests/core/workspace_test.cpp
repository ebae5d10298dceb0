// Workspace keeps its memory when sized for fewer elements, grows when sized for more, and
// always presents the requested shape.
#include <cstdint>

#include "check.hpp"
#include "hoil/core/workspace.hpp"

namespace {

void keeps_memory_when_shrinking() {
  hoil::Workspace<float> workspace;
  auto large = workspace.resize(30, 40);
  HOIL_CHECK(large.rows() == 30 && large.cols() == 40);
  large.setConstant(1.5f);
  const float* memory = large.data();
  const auto small = workspace.resize(7, 3);
  HOIL_CHECK(small.rows() == 7 && small.cols() == 3);
  HOIL_CHECK_MSG(small.data() == memory, "sizing a workspace smaller moved its memory");
  const auto same_count = workspace.resize(40, 30);
  HOIL_CHECK(same_count.data() == memory && same_count.rows() == 40 && same_count.cols() == 30);
  auto larger = workspace.resize(41, 30);
  HOIL_CHECK(larger.rows() == 41 && larger.cols() == 30);
  larger.setConstant(2.0f);  // all of it is writable
  HOIL_CHECK(workspace.matrix().rows() == 41 && workspace.matrix().cols() == 30 && workspace.matrix().sum() == 2.0f * 41 * 30);
  HOIL_CHECK_MSG(reinterpret_cast<std::uintptr_t>(larger.data()) % 64 == 0, "a workspace starts on a 64-byte boundary");
}

void copies_are_independent() {
  hoil::Workspace<double> a;
  a.resize(2, 2).setConstant(1.0);
  hoil::Workspace<double> b = a;
  b.matrix().setConstant(3.0);
  HOIL_CHECK(a.matrix().sum() == 4.0 && b.matrix().sum() == 12.0 && b.matrix().rows() == 2);
}

}  // namespace

int main() {
  return hoil::test::run("workspace_test", [] {
    keeps_memory_when_shrinking();
    copies_are_independent();
  });
}
