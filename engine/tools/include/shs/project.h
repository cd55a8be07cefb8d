// Projection of equirectangular environment maps onto SH (sphere) or HSH (hemisphere).
//
// Convention (z up, as shs/basis.h): pixel (x, y) of a W x H map covers the azimuths
// [2 pi x / W, 2 pi (x + 1) / W) and the polar angles [pi y / H, pi (y + 1) / H): row 0 at
// the zenith, column 0 at phi = 0 (+x), phi growing with x. The map is taken as constant over
// each pixel, and each basis function is integrated over each pixel exactly (the polar part
// by Gauss-Legendre quadrature in an angle where it is smooth, the azimuthal part in closed
// form), so pixel solid angles are exact and a constant map projects to c_0 sqrt(area) to
// rounding. On the hemisphere only z >= 0 counts (rows below the horizon are ignored, a row
// across it counts its upper part).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"
#include "shs/image.h"

namespace shs {

enum class Channel : uint8_t { kLuminance, kRed, kGreen, kBlue };

SHS_API const char* ChannelName(Channel channel);

// One channel of an image, row-major; luminance is Rec. 709 (0.2126 R + 0.7152 G + 0.0722 B,
// the primaries of sRGB and of most renderers' linear RGB).
SHS_API std::vector<float> ImageChannel(const Image& image, Channel channel);

// Coefficients of degree L (index l(l+1) + m) of a W x H equirectangular map. Throws
// shs::Error for bad sizes or a non-finite value.
SHS_API std::vector<double> ProjectEquirect(Domain domain, int degree, int width, int height,
                                            std::span<const float> values);

// How well the coefficients reproduce the map: the relative L2 error over the domain,
// sqrt(integral (map - f)^2 / integral map^2), with f at pixel centres and pixel solid angles
// as weights.
SHS_API double ProjectionError(Domain domain, int degree, std::span<const double> coeffs, int width,
                               int height, std::span<const float> values);

}  // namespace shs
