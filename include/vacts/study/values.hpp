#pragma once
// The `values:` syntax of study files (docs/model.md §8), read in one place for every area that
// takes it (sweep axes, the operating sets of `optimize:`): a list of numbers (or of [x, y, z]
// vectors for a 3-vector path), `{from, to, count}` or `{from, to, step}`, both ends included.
// One formula, so that the same `values:` gives the same doubles wherever it is written.

#include <cstddef>
#include <string>
#include <vector>

#include "vacts/study/reader.hpp"

namespace vacts::study {

/// Reads the `values:` node `vals` of a path of `width` components (1, or 3 for a 3-vector path
/// named `path` in messages) into a flat array of `count * width` values in file units (degrees
/// for angles). At most `max_values` values. `{from, to, count}`: `from + i d` with
/// `d = (to - from)/(count - 1)`, the last value `to` itself. `{from, to, step}`: `from + i step`
/// up to `to`, the last one `to` itself when (to - from)/step is within 1e-9 of an integer.
/// When `value_nodes` is given it receives the list's elements (empty for a range), so that a
/// caller's messages can point at one value. Throws study::Error on bad input.
std::vector<double> read_values(const Reader& vals, int width, const std::string& path,
                                std::size_t max_values, std::vector<Reader>* value_nodes = nullptr);

}  // namespace vacts::study
