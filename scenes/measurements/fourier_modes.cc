#include "scenes/measurements/fourier_modes.h"

#include "common/hdf5_file.h"

#include <cmath>

namespace granscale::scenes
{
  FourierModes::FourierModes(int dim)
    : dim_(dim)
    , row_(2 * (2 + dim) * dim)
  {}

  void FourierModes::add(const ParticleSample &sample)
  {
    const int dim = dim_;
    std::vector<double> row(row_, 0.0);
    for (std::size_t i = 0; i < sample.size(); ++i)
      for (int a = 0; a < dim; ++a)
        {
          const double phase = 2 * M_PI * sample.position(i, a) / sample.points.box[a], c = std::cos(phase),
                       s = -std::sin(phase);
          double *r = &row[a * 2 * (1 + dim)];
          r[0] += c;
          r[1] += s;
          double v2 = 0;
          for (int b = 0; b < dim; ++b)
            {
              const double vb = sample.velocity(i, b);
              r[2 + 2 * b] += vb * c;
              r[3 + 2 * b] += vb * s;
              v2 += vb * vb;
            }
          double *e = &row[dim * 2 * (1 + dim) + 2 * a];
          e[0] += v2 * c;
          e[1] += v2 * s;
        }
    modes_.insert(modes_.end(), row.begin(), row.end());
  }

  void FourierModes::save(BinaryWriter &put) const { put(modes_); }

  void FourierModes::load(BinaryReader &get) { get(modes_); }

  void FourierModes::write(Hdf5File &h5) const
  {
    h5.write("/timeseries/fourier_modes", modes_, modes_.size() / row_, std::size_t(row_));
    h5.attribute("/timeseries/fourier_modes", "description",
                 "per sample (rows), for each axis a the lowest wavevector k = 2 pi e_a / L: Re, Im of sum_i "
                 "exp(-i k.x_i), then Re, Im of sum_i v_ib exp(-i k.x_i) for b = 0 .. dim-1; after the dim such "
                 "blocks, for each axis a Re, Im of sum_i |v_i|^2 exp(-i k.x_i)");
  }
} // namespace granscale::scenes
