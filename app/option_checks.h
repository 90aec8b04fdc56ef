#pragma once
// Checks of the numeric command-line options (CLI11 validators). A value that is not what the
// option takes is a usage error whose message says what it takes, the range printed as a
// person writes it: "--checkpoint-every: expected a whole number from 0 to 1000000, got '2.5'".
#include <CLI/CLI.hpp>

#include <initializer_list>

namespace guidesim {

// A whole number (decimal digits, an optional sign) from lo to hi.
CLI::Validator WholeNumberIn(long long lo, long long hi);
// A whole number, one of `allowed` (in the order given): "expected 1, 2 or 4, got '3'".
CLI::Validator WholeNumberOf(std::initializer_list<long long> allowed);
// A finite number from lo to hi; not infinity, NaN or a value past the range of a double.
CLI::Validator NumberIn(double lo, double hi);

}  // namespace guidesim
