// Observation spaces model the concept, batch into matrices column by column, and IndexSplit
// selects the features it names and refuses bad index lists.
#include <array>
#include <vector>

#include "check.hpp"
#include "hoil/core/observation_space.hpp"
#include "hoil/core/spaces/box.hpp"
#include "hoil/core/spaces/discrete.hpp"
#include "hoil/core/spaces/index_split.hpp"
#include "hoil/core/spaces/pixels.hpp"
#include "hoil/core/spaces/ram.hpp"

namespace {

using namespace hoil;

static_assert(ObservationSpace<Box<11>> && ObservationSpace<Pixels<84, 84, 4>> && ObservationSpace<Ram<128>> &&
              ObservationSpace<IndexSplit<11, 6>>);
static_assert(!ObservationSpace<Discrete<4>>, "an action space is not an observation space");
static_assert(check_observation_space<Pixels<84, 84, 4>>());

void box_batches() {
  const Box<3> space;
  const std::vector<Box<3>::value_type> observations{{1, 2, 3}, {4, 5, 6}};
  Matrix<float> batch;
  write_batch(space, std::span(observations), batch);
  HOIL_CHECK(batch.rows() == 3 && batch.cols() == 2);
  HOIL_CHECK(batch(0, 1) == 4 && batch(2, 0) == 3);
}

void pixels_layout() {
  using P = Pixels<2, 3, 4>;
  static_assert(P::shape()[0] == 2 && P::shape()[1] == 3 && P::shape()[2] == 4 && P::flat_size() == 24);
  HOIL_CHECK(P::index(0, 0, 1) == 1);   // channels fastest
  HOIL_CHECK(P::index(0, 1, 0) == 4);   // then columns
  HOIL_CHECK(P::index(1, 0, 0) == 12);  // then rows
  P::value_type frame{};
  frame[P::index(1, 2, 3)] = 255;
  Matrix<std::uint8_t> batch;
  const std::vector<P::value_type> frames{frame};
  write_batch(P{}, std::span(frames), batch);
  HOIL_CHECK(batch(23, 0) == 255);
}

void index_split() {
  // Hopper's O_E keeps 6 of its 11 features (the indices here are an example, not the paper's).
  const IndexSplit<11, 3> split(std::array<std::size_t, 3>{0, 5, 10});
  Box<11>::value_type full{};
  for (std::size_t i = 0; i < 11; ++i) full[i] = float(i) * 10;
  const auto view = split.select(full);
  HOIL_CHECK(view[0] == 0 && view[1] == 50 && view[2] == 100);
  HOIL_CHECK_THROWS(invalid_argument, (IndexSplit<11, 2>(std::array<std::size_t, 2>{3, 11})), "index 11 at position 1 is out of range");
  HOIL_CHECK_THROWS(invalid_argument, (IndexSplit<11, 2>(std::array<std::size_t, 2>{4, 4})), "index 4 appears twice");
}

void discrete() {
  HOIL_CHECK(Discrete<4>::contains(3) && !Discrete<4>::contains(4) && !Discrete<4>::contains(-1));
}

}  // namespace

int main() {
  return hoil::test::run("spaces_test", [] {
    box_batches();
    pixels_layout();
    index_split();
    discrete();
  });
}
