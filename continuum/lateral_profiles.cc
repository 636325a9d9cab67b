// Lateral profiles and rolls of a walled 2D grid sample; see lateral_profiles.h.
#include "continuum/lateral_profiles.h"

#include <algorithm>
#include <cmath>
#include <complex>

namespace granscale::continuum
{
  LateralProfiles lateral_profiles(const std::vector<double> &grid, unsigned int cells_x, unsigned int cells_y,
                                   double height)
  {
    constexpr int comps = 4;
    LateralProfiles p;
    p.y.resize(cells_y);
    p.n.assign(cells_y, 0.0);
    p.T.assign(cells_y, 0.0);
    p.rms_uy.assign(cells_y, 0.0);
    double best_power = 0;
    for (unsigned int j = 0; j < cells_y; ++j)
      {
        p.y[j] = (j + 0.5) * height / cells_y;
        double n = 0, nT = 0, uy2 = 0;
        for (unsigned int i = 0; i < cells_x; ++i)
          {
            const double *f = &grid[(j * cells_x + i) * comps];
            n += f[0];
            nT += f[0] * f[3];
            uy2 += f[2] * f[2];
          }
        p.n[j] = n / cells_x;
        p.T[j] = n > 0 ? nT / n : 0.0;
        p.rms_uy[j] = p.T[j] > 0 ? std::sqrt(uy2 / cells_x / p.T[j]) : 0.0;
        if (p.rms_uy[j] > p.roll_amplitude)
          {
            p.roll_amplitude = p.rms_uy[j];
            p.roll_height = p.y[j];
          }
      }
    // the lateral Fourier index of u_y with the most power at the rolls' height
    if (p.roll_amplitude > 0)
      {
        const unsigned int j = std::min(cells_y - 1, unsigned(p.roll_height / height * cells_y));
        for (unsigned int m = 1; m <= cells_x / 2; ++m)
          {
            std::complex<double> c(0.0, 0.0);
            for (unsigned int i = 0; i < cells_x; ++i)
              c += grid[(j * cells_x + i) * comps + 2] * std::polar(1.0, -2 * M_PI * m * (i + 0.5) / cells_x);
            if (std::norm(c) > best_power)
              {
                best_power = std::norm(c);
                p.roll_mode = m;
              }
          }
      }
    return p;
  }
} // namespace granscale::continuum
