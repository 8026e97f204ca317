#pragma once
// "FROM:TO:COUNT": COUNT equally spaced values from FROM to TO (both included; COUNT = 1 gives
// FROM), as `knudsen bvp --sweep` and the axes of `knudsen study` read them.

#include <string_view>
#include <vector>

namespace knudsen {

// InputError starting with `what` (the option or key) for anything else: not three numbers, or
// COUNT not a whole number from 1 to 100000.
std::vector<double> parse_range(std::string_view spec, std::string_view what);

}  // namespace knudsen
