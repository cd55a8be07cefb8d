// Coefficient vectors as text: numbers separated by whitespace, commas or newlines, `#`
// starting a comment to the end of the line, in the index order i = l(l+1) + m.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "shs/export.h"

namespace shs {

// Parses the numbers; throws shs::Error (kInvalidArgument) naming `source`, the line and the
// text of anything that is not a finite number, or a count that is not (L+1)^2 for any L.
SHS_API std::vector<double> ParseCoefficients(std::string_view text, const std::string& source);

// Reads and parses a file (kIo if it cannot be read).
SHS_API std::vector<double> ReadCoefficients(const std::string& path);

// Writes a vector in that form, one band per line after a '#' comment line, with 17
// significant digits (it reads back exactly), atomically (shs::AtomicFile).
SHS_API void SaveCoefficients(const std::string& path, const std::vector<double>& coeffs,
                              const std::string& comment);

// The degree L of a vector of (L+1)^2 coefficients.
SHS_API int CoefficientDegree(size_t count);

}  // namespace shs
