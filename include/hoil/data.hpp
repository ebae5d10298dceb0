// Everything of hoil's demonstration data: episodes in memory, the recorder a collector fills,
// the HDF5 writer and reader (Minari's layout), and subsets of a dataset.
#pragma once

#include "hoil/data/dataset.hpp"
#include "hoil/data/hdf5.hpp"
#include "hoil/data/layout.hpp"
#include "hoil/data/posix_file.hpp"
#include "hoil/data/reader.hpp"
#include "hoil/data/recorder.hpp"
#include "hoil/data/seal.hpp"
#include "hoil/data/spec.hpp"
#include "hoil/data/subset.hpp"
#include "hoil/data/trajectory.hpp"
#include "hoil/data/validate.hpp"
#include "hoil/data/writer.hpp"
